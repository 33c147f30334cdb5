#include "ris/inference/prediction.h"
#include "ris/inference/detail/predictor_support.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "ris/inference/model_cache.h"

namespace ris::inference {

using grounding::SemanticPointCloud;
using grounding::WordId;

std::vector<WordId> Query::context_of(WordId w) const {
  std::vector<WordId> out;
  bool skipped = false;
  for (WordId o : occurrences) {
    if (o == w && !skipped) {
      skipped = true;
      continue;
    }
    out.push_back(o);
  }
  return out;
}

std::vector<std::pair<WordId, std::size_t>> Query::context_counts(WordId w) const {
  std::vector<std::pair<WordId, std::size_t>> counts;
  for (WordId c : context_of(w)) {
    auto f = std::find_if(counts.begin(), counts.end(), [&](const auto& e) { return e.first == c; });
    if (f == counts.end()) {
      counts.emplace_back(c, 1);
    } else {
      ++f->second;
    }
  }
  return counts;
}

Query resolve_query(const SemanticPointCloud& cloud, const std::vector<std::string>& words) {
  if (words.empty()) throw InputError("the query has no words");
  if (cloud.empty()) throw InputError("the knowledge store is empty: teach some words before asking for a prediction");
  Query q;
  for (const std::string& w : words) {
    const WordId id = cloud.word_id(w);  // throws UnknownWordError naming w and the nearest words
    q.occurrences.push_back(id);
    if (std::find(q.words.begin(), q.words.end(), id) == q.words.end()) {
      q.words.push_back(id);
    } else if (std::find(q.duplicates.begin(), q.duplicates.end(), cloud.word(id)) == q.duplicates.end()) {
      q.duplicates.push_back(cloud.word(id));
    }
  }
  return q;
}

namespace {

bool taught_together(const SemanticPointCloud& cloud, WordId a, WordId b) {
  const bool a_smaller = cloud.points_of(a).size() <= cloud.points_of(b).size();
  const WordId small = a_smaller ? a : b, other = a_smaller ? b : a;
  for (std::uint32_t p : cloud.points_of(small)) {
    const auto& ids = cloud.push_word_ids(cloud.points()[p].push);
    if (std::find(ids.begin(), ids.end(), other) != ids.end()) return true;
  }
  return false;
}

// Covariance of a word shrunk toward the prior by one pseudo-point.
Eigen::MatrixXd shrunk_covariance(const PointStats& s, const Eigen::VectorXd& prior) {
  const double p = static_cast<double>(s.count);
  Eigen::MatrixXd c = p * s.covariance;
  c.diagonal() += prior;
  return c / (p + 1.0);
}

}  // namespace

void finish_prediction(const SemanticPointCloud& cloud, const Query& query, WordStatsCache& cache,
                       Prediction& prediction, const std::vector<WordGaussian>* models) {
  assert(!models || models->size() == query.words.size());
  prediction.undefined_angles.clear();
  prediction.point = cloud.schema().denormalize(prediction.normalized, &prediction.undefined_angles);
  prediction.duplicates = query.duplicates;
  for (std::size_t i : prediction.undefined_angles) {
    prediction.warnings.push_back(fmt::format("the predicted '{}' has no defined angle (its words' values cancel out)",
                                              cloud.schema()[i].name));
  }
  // A value outside the schema's range is no object the robot has a unit for (a plane through far points, an
  // extrapolated context): flagged, whatever the predictor.
  prediction.out_of_range.clear();
  for (std::size_t i = 0; i < cloud.schema().size(); ++i) {
    const features::FeatureDef& d = cloud.schema()[i];
    const double x = prediction.point[static_cast<Eigen::Index>(i)];
    const double slack = Prediction::kRangeTolerance * (d.hi - d.lo);
    if (d.periodic || (x >= d.lo - slack && x <= d.hi + slack)) continue;
    prediction.out_of_range.push_back(i);
    prediction.warnings.push_back(fmt::format("the predicted '{}' is {:.6g}{}, outside its range {:g}..{:g}", d.name, x,
                                              d.unit.empty() ? "" : " " + d.unit, d.lo, d.hi));
  }
  // Contradiction check over pairs of distinct words never taught together.
  const double n = static_cast<double>(cloud.schema().normalized_size());
  // Without the predictor's own models: the word's whole cloud, shrunk (kept here for the views below).
  std::vector<Eigen::MatrixXd> shrunk(query.words.size());
  auto gaussian = [&](std::size_t i) {
    if (models) return (*models)[i];
    const PointStats& s = cache.moments(cloud, query.words[i]);
    if (shrunk[i].size() == 0) shrunk[i] = shrunk_covariance(s, cache.prior_variance(cloud));
    return WordGaussian{&s.mean, &shrunk[i]};
  };
  for (std::size_t i = 0; i < query.words.size(); ++i) {
    for (std::size_t j = i + 1; j < query.words.size(); ++j) {
      const WordId a = query.words[i], b = query.words[j];
      if (taught_together(cloud, a, b)) continue;
      const WordGaussian ga = gaussian(i), gb = gaussian(j);
      const Eigen::VectorXd d = *ga.mean - *gb.mean;
      const double d2 = d.dot((*ga.covariance + *gb.covariance).ldlt().solve(d));
      const double z = (std::cbrt(d2 / n) - (1.0 - 2.0 / (9.0 * n))) / std::sqrt(2.0 / (9.0 * n));
      if (z > kContradictionZ) {
        prediction.low_confidence = true;
        prediction.warnings.push_back(fmt::format(
            "'{}' and '{}' were never taught together and their data do not overlap (Mahalanobis distance {:.2f})",
            cloud.word(a), cloud.word(b), std::sqrt(d2)));
      }
    }
  }
}

nlohmann::json Prediction::to_json(const features::FeatureSchema& schema) const {
  nlohmann::json features = nlohmann::json::object();
  for (std::size_t i = 0; i < schema.size() && static_cast<Eigen::Index>(i) < point.size(); ++i) {
    features[schema[i].name] = point[static_cast<Eigen::Index>(i)];
  }
  nlohmann::json words_json = nlohmann::json::array();
  for (const WordDiagnostics& w : words) {
    words_json.push_back({{"word", w.word},
                          {"model", w.model},
                          {"points_used", w.points_used},
                          {"points_total", w.points_total},
                          {"cluster", w.cluster},
                          {"clusters", w.clusters},
                          {"normal_ambiguous", w.normal_ambiguous},
                          {"null_dimension", w.null_dimension},
                          {"residual", w.residual},
                          {"centre", std::vector<double>(w.centre.data(), w.centre.data() + w.centre.size())}});
  }
  return {{"algorithm", algorithm},
          {"point", std::vector<double>(point.data(), point.data() + point.size())},
          {"features", features},
          {"normalized", std::vector<double>(normalized.data(), normalized.data() + normalized.size())},
          {"m_dimension", m_dimension},
          {"least_squares", least_squares},
          {"overdetermined", overdetermined},
          {"low_confidence", low_confidence},
          {"warnings", warnings},
          {"duplicates", duplicates},
          {"undefined_angles", undefined_angles},
          {"out_of_range", out_of_range},
          {"words", words_json}};
}

}  // namespace ris::inference
