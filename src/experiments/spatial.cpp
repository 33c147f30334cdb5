#include "ris/experiments/spatial.h"
#include "ris/features/names.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "ris/core/error.h"
#include "ris/core/seed.h"

namespace ris::experiments {

namespace fn = features::name;

namespace {

const char* kVertical[3] = {"bottom", "middle", "top"};     // by row, row 0 = bottom
const char* kHorizontal[3] = {"left", "middle", "right"};   // by column, column 0 = left

int third(double v, double size) { return std::clamp(static_cast<int>(std::floor(3.0 * v / size)), 0, 2); }

bool contradictory(const std::string& a, const std::string& b) {
  auto is = [&](const char* x, const char* y) { return (a == x && b == y) || (a == y && b == x); };
  return is("top", "bottom") || is("left", "right");
}

// Does the sample's description hold every word of `words` (set semantics)?
bool described_by(const SpatialSample& s, const std::vector<std::string>& words) {
  return std::all_of(words.begin(), words.end(), [&](const std::string& w) {
    return std::find(s.words.begin(), s.words.end(), w) != s.words.end();
  });
}

SpatialQuery ask(inference::Predictor& predictor, const grounding::SemanticPointCloud& cloud, std::vector<std::string> words,
                 int row, int column, double size) {
  SpatialQuery q;
  q.words = std::move(words);
  q.row = row;
  q.column = column;
  const inference::Prediction p = predictor.predict(cloud, q.words);
  q.predicted = Eigen::Vector2d(p.point[0], p.point[1]);
  q.low_confidence = p.low_confidence;
  q.right = std::isfinite(q.predicted.x()) && std::isfinite(q.predicted.y()) && q.predicted.x() >= 0 &&
            q.predicted.x() <= size && q.predicted.y() >= 0 && q.predicted.y() <= size &&
            third(q.predicted.x(), size) == q.column && third(q.predicted.y(), size) == q.row;
  return q;
}

SpatialVariantResult run_variant(inference::Predictor& predictor, const grounding::SemanticPointCloud& cloud,
                                 const SpatialDataset& data, const SpatialParams& params, bool possessive) {
  SpatialVariantResult out;
  out.predictor = predictor.name();
  out.possessive = possessive;
  const std::vector<std::string> prefixes = possessive ? std::vector<std::string>{"my", "your"}
                                                       : std::vector<std::string>{""};
  const double size = params.image_size;
  for (const std::string& prefix : prefixes) {
    auto with_prefix = [&](std::vector<std::string> words) {
      if (!prefix.empty()) words.insert(words.begin(), prefix);
      return words;
    };
    // Table 7.1 / 7.3 / 7.4 with the RSS of Table 7.2.
    SpatialTable table;
    table.possessive = prefix;
    const auto& names = spatial_words();
    for (const std::string& r : names) {
      std::vector<SpatialTableCell> row;
      for (const std::string& c : names) {
        SpatialTableCell cell;
        if (!contradictory(r, c)) {
          const std::vector<std::string> words = with_prefix({r, c});
          const inference::Prediction p = predictor.predict(cloud, words);
          cell.defined = true;
          cell.predicted = Eigen::Vector2d(p.point[0], p.point[1]);
          cell.low_confidence = p.low_confidence;
          Eigen::Vector2d sum(0, 0);
          for (const SpatialSample& s : data.test) {
            if (!described_by(s, words)) continue;
            sum += (Eigen::Vector2d(s.x, s.y) - cell.predicted).array().square().matrix();
            ++cell.test_samples;
          }
          cell.has_rss = cell.test_samples > 0;
          cell.rss = sum.cwiseSqrt();
        }
        row.push_back(cell);
      }
      table.cells.push_back(std::move(row));
    }
    out.tables.push_back(std::move(table));
    // The area queries of the cell score.
    for (int row = 2; row >= 0; --row) {
      for (int column = 0; column < 3; ++column) {
        // The robot's left is the demonstrator's right.
        out.queries.push_back(ask(predictor, cloud, with_prefix({kVertical[row], kHorizontal[column]}), row,
                                  prefix == "your" ? 2 - column : column, size));
      }
    }
  }
  return out;
}

grounding::SemanticPointCloud teach(const std::vector<SpatialSample>& samples, const SpatialParams& params,
                                    const std::vector<std::string>& skip = {}) {
  grounding::SemanticPointCloud cloud(spatial_schema(params));
  for (const SpatialSample& s : samples) {
    if (!skip.empty() && s.words == skip) continue;
    cloud.push(s.words, Eigen::Vector2d(s.x, s.y), {"spatial-experiment", "", ""});
  }
  return cloud;
}

}  // namespace

void SpatialParams::validate() const {
  if (samples < 10) throw InputError(fmt::format("samples must be at least 10, got {}", samples));
  if (!(train_fraction > 0.0 && train_fraction < 1.0)) {
    throw InputError(fmt::format("train_fraction must be in (0, 1), got {}", train_fraction));
  }
  if (image_size < 30) throw InputError(fmt::format("image_size must be at least 30 px, got {}", image_size));
  if (circle_radius < 1 || 2 * circle_radius >= image_size / 3) {
    throw InputError(fmt::format("circle_radius must be in [1, image_size/6), got {}", circle_radius));
  }
  if (predictors.empty()) throw InputError("no predictor to run");
  for (const std::string& p : predictors) inference::make_predictor(p, config);  // throws for unknown names
  config.validate();
}

inference::PredictorConfig spatial_thesis_config() {
  inference::PredictorConfig c;
  c.enhanced.omega_max = 0.25;
  c.enhanced.theta_min = 0.03;
  return c;
}

const std::vector<std::string>& spatial_words() {
  static const std::vector<std::string> words{"top", "bottom", "left", "right", "middle"};
  return words;
}

features::FeatureSchema spatial_schema(const SpatialParams& params) {
  const double s = params.image_size;
  return features::FeatureSchema({{fn::centroid_x, "px", 0.0, s, false}, {fn::centroid_y, "px", 0.0, s, false}});
}

SpatialDataset make_spatial_dataset(const SpatialParams& params, bool possessive) {
  params.validate();
  // Positions and coin flips come from separate generators, so both variants share the same images (the
  // thesis adds the coin flip to the same database). Raw 64-bit draws keep the data identical across standard
  // libraries (their distributions are implementation-defined).
  std::mt19937_64 rng(params.seed), coin_rng(derive_seed(params.seed, "coin"));
  const int size = params.image_size, r = params.circle_radius;
  const double low = r + 0.5, high = size - r - 0.5;
  auto position = [&](std::mt19937_64& g) { return low + (high - low) * static_cast<double>(g() >> 11) * 0x1.0p-53; };
  auto coin = [&](std::mt19937_64& g) { return (g() >> 63) != 0; };
  cv::Mat image(size, size, CV_8UC1);  // reused for every sample
  std::vector<SpatialSample> samples;
  samples.reserve(static_cast<std::size_t>(params.samples));
  for (int i = 0; i < params.samples; ++i) {
    image.setTo(0);
    // Sub-pixel centre: cv::circle takes fixed-point coordinates with `shift` fractional bits.
    constexpr int kShift = 4;
    const double cx = position(rng);
    const double cy_up = position(rng);
    // Drawing coordinates put pixel centres at integers; ours put pixel edges there (a pixel spans [j, j+1)).
    const cv::Point centre(static_cast<int>(std::lround((cx - 0.5) * (1 << kShift))),
                           static_cast<int>(std::lround((size - cy_up - 0.5) * (1 << kShift))));
    cv::circle(image, centre, r << kShift, cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
    const cv::Moments m = cv::moments(image, true);
    SpatialSample s;
    // Pixel (i, j) covers [j, j+1) × [i, i+1): its centre is at j + 0.5. y is flipped to point up.
    s.x = m.m10 / m.m00 + 0.5;
    s.y = size - (m.m01 / m.m00 + 0.5);
    s.drawn_x = centre.x / double(1 << kShift) + 0.5;
    s.drawn_y = size - (centre.y / double(1 << kShift) + 0.5);
    s.column = third(s.x, size);
    s.row = third(s.y, size);
    const bool yours = possessive && coin(coin_rng);
    const int described_column = yours ? 2 - s.column : s.column;
    if (possessive) s.possessive = yours ? "your" : "my";
    if (possessive) s.words.push_back(s.possessive);
    s.words.push_back(kVertical[s.row]);
    s.words.push_back(kHorizontal[described_column]);
    samples.push_back(std::move(s));
  }
  SpatialDataset data;
  const auto train = static_cast<std::size_t>(std::lround(params.train_fraction * params.samples));
  data.train.assign(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(train));
  data.test.assign(samples.begin() + static_cast<std::ptrdiff_t>(train), samples.end());
  return data;
}

int SpatialVariantResult::right() const {
  return static_cast<int>(std::count_if(queries.begin(), queries.end(), [](const SpatialQuery& q) { return q.right; }));
}

SpatialResult run_spatial(const SpatialParams& params) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  SpatialResult result;
  result.params = params;
  for (bool possessive : {false, true}) {
    const SpatialDataset data = make_spatial_dataset(params, possessive);
    const grounding::SemanticPointCloud& cloud =
        (possessive ? result.possessive_cloud : result.two_word_cloud) = teach(data.train, params);
    for (const std::string& name : params.predictors) {
      auto predictor = inference::make_predictor(name, params.config);
      (possessive ? result.possessive : result.two_word).push_back(
          run_variant(*predictor, cloud, data, params, possessive));
    }
    if (possessive) continue;
    // Novel combinations: each area query against a cloud that never saw its two words together.
    for (const std::string& name : params.predictors) {
      SpatialVariantResult v;
      v.predictor = name;
      for (int row = 2; row >= 0; --row) {
        for (int column = 0; column < 3; ++column) {
          const std::vector<std::string> words{kVertical[row], kHorizontal[column]};
          const grounding::SemanticPointCloud held_out = teach(data.train, params, words);
          auto predictor = inference::make_predictor(name, params.config);
          v.queries.push_back(ask(*predictor, held_out, words, row, column, params.image_size));
        }
      }
      result.novel.push_back(std::move(v));
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

nlohmann::json SpatialResult::to_json() const {
  nlohmann::json scores = nlohmann::json::object();
  nlohmann::json details = nlohmann::json::object();
  for (std::size_t i = 0; i < two_word.size(); ++i) {
    const SpatialVariantResult& a = two_word[i];
    const SpatialVariantResult& b = possessive[i];
    scores[a.predictor] = {{"two_word", {a.right(), a.of()}},
                           {"possessive", {b.right(), b.of()}},
                           {"novel", {novel[i].right(), novel[i].of()}}};
    nlohmann::json queries = nlohmann::json::array();
    for (const SpatialVariantResult* v : {&a, &b}) {
      for (const SpatialQuery& q : v->queries) {
        queries.push_back({{"words", q.words},
                           {"predicted", {q.predicted.x(), q.predicted.y()}},
                           {"right", q.right},
                           {"low_confidence", q.low_confidence}});
      }
    }
    details[a.predictor] = queries;
  }
  return {{"experiment", "spatial"},
          {"seed", params.seed},
          {"samples", params.samples},
          {"train_fraction", params.train_fraction},
          {"config", params.config.to_json()},
          {"cell_score", scores},
          {"queries", details},
          {"seconds", seconds}};
}

SpatialSweep run_spatial_sweep(SpatialParams params, const std::vector<std::uint64_t>& seeds,
                               const std::function<void(std::size_t, std::size_t)>& progress) {
  SpatialSweep sweep;
  sweep.seeds = seeds;
  sweep.predictors = params.predictors;
  sweep.two_word.assign(params.predictors.size(), {});
  sweep.possessive.assign(params.predictors.size(), {});
  sweep.novel.assign(params.predictors.size(), {});
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    params.seed = seeds[s];
    const SpatialResult r = run_spatial(params);
    for (std::size_t p = 0; p < r.two_word.size(); ++p) {
      sweep.two_word[p].push_back(r.two_word[p].right());
      sweep.possessive[p].push_back(r.possessive[p].right());
      sweep.novel[p].push_back(r.novel[p].right());
    }
    if (progress) progress(s + 1, seeds.size());
  }
  return sweep;
}

namespace {

double median(std::vector<int> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

nlohmann::json SpatialSweep::to_json() const {
  nlohmann::json j = {{"seeds", seeds}, {"predictors", nlohmann::json::object()}};
  for (std::size_t p = 0; p < predictors.size(); ++p) {
    j["predictors"][predictors[p]] = {
        {"two_word", two_word[p]},
        {"possessive", possessive[p]},
        {"two_word_median", median(two_word[p])},
        {"possessive_median", median(possessive[p])},
        {"two_word_perfect_seeds", std::count(two_word[p].begin(), two_word[p].end(), 9)},
        {"possessive_perfect_seeds", std::count(possessive[p].begin(), possessive[p].end(), 18)},
        {"novel", novel[p]},
        {"novel_median", median(novel[p])}};
  }
  return j;
}

std::string SpatialSweep::to_markdown() const {
  std::string s = fmt::format("Cell scores over {} seeds ({}..{})\n\n", seeds.size(), seeds.empty() ? 0 : seeds.front(),
                              seeds.empty() ? 0 : seeds.back());
  s += "| predictor | two-word median (of 9) | seeds at 9/9 | min | possessive median (of 18) | seeds at 18/18 | min "
       "| novel median (of 9) | seeds at 9/9 |\n";
  s += "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t p = 0; p < predictors.size(); ++p) {
    s += fmt::format("| {} | {} | {}/{} | {} | {} | {}/{} | {} | {} | {}/{} |\n", predictors[p], median(two_word[p]),
                     std::count(two_word[p].begin(), two_word[p].end(), 9), seeds.size(),
                     two_word[p].empty() ? 0 : *std::min_element(two_word[p].begin(), two_word[p].end()),
                     median(possessive[p]), std::count(possessive[p].begin(), possessive[p].end(), 18), seeds.size(),
                     possessive[p].empty() ? 0 : *std::min_element(possessive[p].begin(), possessive[p].end()),
                     median(novel[p]), std::count(novel[p].begin(), novel[p].end(), 9), seeds.size());
  }
  return s;
}

}  // namespace ris::experiments
