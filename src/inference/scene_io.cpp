#include "ris/inference/scene_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <iterator>

#include "ris/core/config.h"
#include "ris/core/error.h"
#include "ris/grounding/csv.h"

namespace ris::inference {

namespace {

std::vector<double> finite_numbers(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array()) throw InputError(fmt::format("{}: expected an array of numbers, got {}", what, config::describe(&j)));
  std::vector<double> v;
  for (const auto& x : j) {
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      throw InputError(fmt::format("{}: expected finite numbers, got {}", what, config::describe(&x)));
    v.push_back(x.get<double>());
  }
  return v;
}

std::vector<features::SceneObject> read_json_scene(const std::filesystem::path& path, std::size_t n) {
  const nlohmann::json j = config::read_json_file(path);
  const nlohmann::json& arr = j.is_object() && j.contains("objects") ? j["objects"] : j;
  const std::string where = "scene '" + path.string() + "'";
  if (!arr.is_array()) throw InputError(where + ": expected a JSON array of objects");
  std::vector<features::SceneObject> scene;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const auto& o = arr[i];
    const std::string what = fmt::format("{} object {}", where, i);
    if (!o.is_object()) throw InputError(what + ": expected an object {\"label\", \"features\", \"position\"}");
    features::SceneObject s;
    s.label = fmt::format("object {}", i);
    if (o.contains("label")) {
      if (!o["label"].is_string()) throw InputError(what + ": the label must be a string");
      s.label = o["label"].get<std::string>();
    }
    if (!o.contains("features")) throw InputError(what + ": no \"features\"");
    const auto f = finite_numbers(o["features"], what + " features");
    if (f.size() != n) throw InputError(fmt::format("{}: {} features, expected {}", what, f.size(), n));
    s.features = Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<Eigen::Index>(f.size()));
    if (o.contains("position")) {
      const auto p = finite_numbers(o["position"], what + " position");
      if (p.size() != 3) throw InputError(fmt::format("{}: position needs 3 values", what));
      s.position = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    scene.push_back(std::move(s));
  }
  return scene;
}

std::vector<features::SceneObject> read_csv_scene(const std::filesystem::path& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read scene '" + path.string() + "'");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string where = "scene '" + path.string() + "'";
  std::vector<features::SceneObject> scene;
  std::vector<grounding::CsvRecord> records;
  try {
    records = grounding::parse_csv(text);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  for (std::size_t r = 0; r < records.size(); ++r) {
    const auto& rec = records[r];
    const std::string_view label = grounding::trim_csv_field(rec.fields[0]);
    if (label.starts_with('#') || (r == 0 && label == "label")) continue;
    if (rec.fields.size() != n + 1 && rec.fields.size() != n + 4)
      throw InputError(fmt::format("{} line {}: {} fields, expected label + {} features [+ x, y, z]", where, rec.line,
                                   rec.fields.size(), n));
    features::SceneObject s;
    s.label = std::string(label);
    std::vector<double> v;
    try {
      for (std::size_t k = 1; k < rec.fields.size(); ++k)
        v.push_back(grounding::parse_csv_double(rec.fields[k], rec.line, fmt::format("field {}", k + 1)));
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    s.features = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(n));
    if (v.size() == n + 3) s.position = Eigen::Vector3d(v[n], v[n + 1], v[n + 2]);
    scene.push_back(std::move(s));
  }
  return scene;
}

}  // namespace

std::vector<features::SceneObject> read_scene(const std::filesystem::path& path, std::size_t dimension) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".csv" ? read_csv_scene(path, dimension) : read_json_scene(path, dimension);
}

}  // namespace ris::inference
