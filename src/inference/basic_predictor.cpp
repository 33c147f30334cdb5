#include "ris/inference/basic_predictor.h"
#include "ris/inference/detail/predictor_support.h"

#include <Eigen/LU>

#include "ris/inference/affine.h"

namespace ris::inference {

BasicPredictor::BasicPredictor(BasicParams params) : params_(params), cache_(params.cache_models) {
  params_.validate();
}

Prediction BasicPredictor::predict(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words) {
  const Query query = resolve_query(cloud, words);
  cache_.begin_query();
  Prediction pred;
  pred.algorithm = name();
  const auto n = static_cast<Eigen::Index>(cloud.schema().normalized_size());
  std::vector<Hyperplane> planes;
  for (grounding::WordId w : query.words) {
    const PointStats& stats = cache_.moments(cloud, w);
    planes.push_back(cache_.hyperplane(cloud, w));
    WordDiagnostics d;
    d.word = cloud.word(w);
    d.model = query.words.size() == 1 ? "centre" : "plane";
    d.points_used = d.points_total = stats.count;
    d.null_dimension = planes.back().null_dimension;
    d.normal_ambiguous = planes.back().ambiguous();
    d.centre = cloud.schema().denormalize(stats.mean);
    pred.words.push_back(std::move(d));
  }
  const auto q = static_cast<Eigen::Index>(planes.size());
  if (q == 1) {
    // Special case q = 1: no intersection; the centre of mass is the solution.
    pred.normalized = planes.front().centre;
    pred.m_dimension = static_cast<int>(n - 1);
    pred.words.front().residual = 0.0;
  } else {
    bool solved = false;
    if (q == n) {
      // Special case q = N: M is a point, the solution of A x = b.
      Eigen::MatrixXd a(q, n);
      Eigen::VectorXd b(q);
      for (Eigen::Index i = 0; i < q; ++i) a.row(i) = planes[i].normal.transpose(), b[i] = planes[i].offset;
      Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
      lu.setThreshold(kDependenceTolerance);  // the rank decision of the general path's MGS
      if (lu.isInvertible()) {
        pred.normalized = lu.solve(b);
        pred.m_dimension = 0;
        for (Eigen::Index i = 0; i < q; ++i) {
          pred.words[i].residual = std::abs(planes[i].normal.dot(pred.normalized) - planes[i].offset);
        }
        solved = true;
      }
    }
    if (!solved) intersect_project_average(planes, std::vector<bool>(planes.size(), true), pred);
  }
  for (const WordDiagnostics& d : pred.words) {
    if (d.normal_ambiguous && d.model == "plane") {
      pred.warnings.push_back("'" + d.word + "' has fewer independent samples than dimensions: its hyperplane normal " +
                              "is not unique and was chosen deterministically");
    }
  }
  finish_prediction(cloud, query, cache_, pred);
  return pred;
}

}  // namespace ris::inference
