// ris predict | recognize: the Imagination Core.
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common.h"
#include "ris/core/error.h"
#include "ris/inference/recognition.h"
#include "ris/vision/overlay.h"
#include "vision_options.h"

namespace ris::app {

namespace {

struct PredictCmd {
  StoreArgs store;
  PredictArgs predict;
  std::vector<std::string> words;
  bool json = false;
};

struct RecognizeCmd {
  StoreArgs store;
  PredictArgs predict;
  std::vector<std::string> words;
  std::string scene;
  std::string image;
  std::string overlay;
  VisionArgs vision;
  std::string metric = "predictor";
  bool json = false;
};

void print_prediction(const inference::Prediction& p, const grounding::FeatureSchema& schema) {
  std::cout << fmt::format("{} prediction", p.algorithm);
  if (p.m_dimension >= 0) std::cout << fmt::format(" (dim M = {})", p.m_dimension);
  std::cout << (p.low_confidence ? "  [LOW CONFIDENCE]" : "") << "\n";
  for (std::size_t i = 0; i < schema.size(); ++i) {
    std::cout << fmt::format("  {:<20} {:>12.4f} {}\n", schema[i].name, p.point[static_cast<Eigen::Index>(i)],
                             schema[i].unit);
  }
  std::cout << "  words:\n";
  for (const auto& w : p.words) {
    std::cout << fmt::format("    {:<14} {:<8} {} of {} point(s)", w.word, w.model, w.points_used, w.points_total);
    if (w.clusters > 1) std::cout << fmt::format(", cluster {} of {}", w.cluster, w.clusters);
    if (w.normal_ambiguous) std::cout << fmt::format(", normal not unique (eigenspace dim {})", w.null_dimension);
    std::cout << fmt::format(", residual {:.4g}\n", w.residual);
  }
  for (const std::string& d : p.duplicates) std::cout << "  note: '" << d << "' was given more than once\n";
  for (const std::string& w : p.warnings) std::cout << "  warning: " << w << "\n";
}

// Scene: JSON [{"label", "features": [...], "position": [x, y, z]}] or CSV "label,<features...>[,x,y,z]".
std::vector<inference::SceneObject> read_scene(const std::string& path, std::size_t n) {
  std::vector<inference::SceneObject> scene;
  const bool csv = path.size() >= 4 && path.substr(path.size() - 4) == ".csv";
  if (!csv) {
    const nlohmann::json j = read_json_file(path);
    const nlohmann::json& arr = j.is_object() && j.contains("objects") ? j["objects"] : j;
    if (!arr.is_array()) throw InputError("scene '" + path + "': expected a JSON array of objects");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const auto& o = arr[i];
      inference::SceneObject s;
      try {
        s.label = o.value("label", fmt::format("object {}", i));
        const auto f = o.at("features").get<std::vector<double>>();
        s.features = Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<Eigen::Index>(f.size()));
        if (o.contains("position")) {
          const auto p = o["position"].get<std::vector<double>>();
          if (p.size() != 3) throw InputError(fmt::format("scene '{}' object {}: position needs 3 values", path, i));
          s.position = Eigen::Vector3d(p[0], p[1], p[2]);
        }
      } catch (const nlohmann::json::exception& e) {
        throw InputError(fmt::format("scene '{}' object {}: {}", path, i, e.what()));
      }
      scene.push_back(std::move(s));
    }
    return scene;
  }
  std::ifstream in(path);
  if (!in) throw InputError("cannot read scene '" + path + "'");
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || (line_no == 1 && line.rfind("label", 0) == 0)) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != n + 1 && cells.size() != n + 4) {
      throw InputError(fmt::format("scene '{}' line {}: {} fields, expected label + {} features [+ x, y, z]", path,
                                   line_no, cells.size(), n));
    }
    inference::SceneObject s;
    s.label = cells[0];
    std::vector<double> v;
    for (std::size_t k = 1; k < cells.size(); ++k) {
      try {
        v.push_back(std::stod(cells[k]));
      } catch (const std::exception&) {
        throw InputError(fmt::format("scene '{}' line {}: field {} '{}' is not a number", path, line_no, k + 1, cells[k]));
      }
    }
    s.features = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(n));
    if (v.size() == n + 3) s.position = Eigen::Vector3d(v[n], v[n + 1], v[n + 2]);
    scene.push_back(std::move(s));
  }
  return scene;
}

}  // namespace

void register_inference_commands(CLI::App& app) {
  auto pa = std::make_shared<PredictCmd>();
  CLI::App* predict = app.add_subcommand("predict", "Predict the features of an object described by words (I_1)");
  add_db_option(*predict, pa->store);
  add_predict_options(*predict, pa->predict);
  predict->add_option("words", pa->words, "Query words, e.g. small black circle")->required();
  predict->add_flag("--json", pa->json, "Print the prediction and its diagnostics as JSON");
  predict->callback([pa] {
    grounding::Store store(pa->store.db, {.create_if_missing = false, .read_only = true});
    auto predictor = make_predictor(pa->predict);
    const inference::Prediction p = predictor->predict(store.cloud(), pa->words);
    if (pa->json) {
      std::cout << p.to_json(store.cloud().schema()).dump(2) << "\n";
    } else {
      print_prediction(p, store.cloud().schema());
    }
  });

  auto ra = std::make_shared<RecognizeCmd>();
  CLI::App* recognize = app.add_subcommand("recognize", "Rank a scene's objects by how well they fit the words (I_2A)");
  add_db_option(*recognize, ra->store);
  add_predict_options(*recognize, ra->predict);
  recognize->add_option("--scene", ra->scene, "Scene objects: JSON or CSV (label, features..., [x, y, z])");
  recognize->add_option("--image", ra->image, "Or: segment this image and rank its objects");
  recognize->add_option("--overlay", ra->overlay, "With --image: write an overlay PNG with the winner marked");
  add_vision_options(*recognize, ra->vision);
  recognize->add_option("--metric", ra->metric, "predictor (the predictor's own metric) or euclidean (the thesis')")
      ->capture_default_str()
      ->check(CLI::IsMember({"predictor", "euclidean"}));
  recognize->add_option("words", ra->words, "Query words")->required();
  recognize->add_flag("--json", ra->json, "Print JSON");
  recognize->callback([ra] {
    if (ra->scene.empty() == ra->image.empty())
      throw InputError("ris recognize: give the scene either with --scene or with --image, exactly one of them");
    if (ra->image.empty()) {
      if (!ra->overlay.empty()) throw InputError("ris recognize: --overlay needs --image");
      const std::string flag = first_image_option(ra->vision);
      if (!flag.empty()) throw InputError("ris recognize: " + flag + " needs --image");
    }
    grounding::Store store(ra->store.db, {.create_if_missing = false, .read_only = true});
    std::vector<inference::SceneObject> scene;
    vision::Frame frame;
    vision::ImageSegmentation seg;
    if (!ra->image.empty()) {
      frame.bgr = vision::read_image(ra->image);
      frame.source = ra->image;
      load_geometry(ra->vision).apply(frame);
      seg = vision::ImageSegmenter(segmentation_params(ra->vision)).segment(frame);
      scene = scene_from_image(seg, image_feature_subset(store.cloud().schema()));
    } else {
      scene = read_scene(ra->scene, store.cloud().dimension());
    }
    auto predictor = make_predictor(ra->predict);
    const inference::Prediction p = predictor->predict(store.cloud(), ra->words);
    const inference::Ranking r = inference::recognize(p, store.cloud().schema(), scene, inference::parse_metric(ra->metric));
    if (!ra->overlay.empty()) {
      std::vector<std::string> labels;
      for (std::size_t k = 0; k < scene.size(); ++k) labels.push_back(scene[k].label);
      for (std::size_t i = 0; i < r.matches.size(); ++i)
        labels[r.matches[i].index] += fmt::format(" {}. d={:.2f}", i + 1, r.matches[i].distance);
      std::optional<std::size_t> winner;
      if (!r.matches.empty()) winner = r.matches[0].index;
      vision::write_image(ra->overlay, vision::draw_overlay(frame.bgr, seg, labels, winner));
    }
    if (ra->json) {
      nlohmann::json ranked = nlohmann::json::array();
      for (const auto& m : r.matches) {
        nlohmann::json o = {{"index", m.index}, {"label", scene[m.index].label}, {"distance", m.distance}};
        if (scene[m.index].position) {
          const auto& x = *scene[m.index].position;
          o["position"] = {x.x(), x.y(), x.z()};
        }
        ranked.push_back(o);
      }
      std::cout << nlohmann::json{{"metric", r.metric}, {"ranking", ranked}, {"prediction", p.to_json(store.cloud().schema())}}
                       .dump(2)
                << "\n";
      return;
    }
    if (r.matches.empty()) {
      std::cout << "The scene has no objects.\n";
      return;
    }
    std::cout << fmt::format("{} objects ranked by {} distance to the {} prediction{}:\n", r.matches.size(), r.metric,
                             p.algorithm, p.low_confidence ? " [LOW CONFIDENCE]" : "");
    for (std::size_t i = 0; i < r.matches.size(); ++i) {
      const auto& o = scene[r.matches[i].index];
      std::cout << fmt::format("  {:>2}. {:<20} {:>10.4f}", i + 1, o.label, r.matches[i].distance);
      if (o.position) std::cout << fmt::format("   at ({:.3f}, {:.3f}, {:.3f}) m", o.position->x(), o.position->y(), o.position->z());
      std::cout << "\n";
    }
  });
}

}  // namespace ris::app
