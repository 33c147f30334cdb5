// Prediction I_1 timings.
//
// Conditions: a Semantic Point Cloud of W words × P points per word in an n-dimensional identity-normalized
// Feature Space, built from pushes of 3 distinct random words at the mean of their centres plus noise
// (seed 1). The headline case of the foundation issue is a 3-word query at n = 22, W = 100, P = 100:
//   - "cached": the predictor keeps its per-word models between queries (the normal use);
//   - "uncached": every query recomputes each word's statistics and PCA from its points.
// The scaling families vary one of P, n and q around that case. BM_SingleLinkage times Context Detection
// alone on larger words (its conditions are beside it). Single-threaded; Release build.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "ris/inference/clustering.h"
#include "ris/inference/predictor_factory.h"
#include "ris/inference/recognition.h"

using namespace ris;

namespace {

grounding::SemanticPointCloud make_cloud(int words, int points_per_word, int dim, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.05);
  std::vector<Eigen::VectorXd> centres;
  for (int w = 0; w < words; ++w) centres.push_back(Eigen::VectorXd::NullaryExpr(dim, [&] { return u(rng); }));
  grounding::SemanticPointCloud cloud(features::FeatureSchema::identity(static_cast<std::size_t>(dim)));
  // Every word gets exactly points_per_word points: a shuffled deck of word slots dealt 3 per push.
  std::vector<int> deck;
  for (int w = 0; w < words; ++w) deck.insert(deck.end(), static_cast<std::size_t>(points_per_word), w);
  std::shuffle(deck.begin(), deck.end(), rng);
  for (std::size_t i = 0; i + 3 <= deck.size(); i += 3) {
    std::vector<std::string> names;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(dim);
    for (std::size_t k = i; k < i + 3; ++k) {
      names.push_back("w" + std::to_string(deck[k]));
      f += centres[static_cast<std::size_t>(deck[k])] / 3.0;
    }
    for (int k = 0; k < dim; ++k) f[k] += g(rng);
    cloud.push(names, f, {"bench", "2026-01-01T00:00:00.000Z", ""});
  }
  return cloud;
}

std::vector<std::string> query_of(int q) {
  std::vector<std::string> words;
  for (int i = 0; i < q; ++i) words.push_back("w" + std::to_string(i));
  return words;
}

std::unique_ptr<inference::Predictor> predictor(const std::string& name, bool cached) {
  inference::PredictorConfig c;
  c.basic.cache_models = c.enhanced.cache_models = c.contextual.cache_models = cached;
  c.enhanced.theta_min = 0.001;
  return inference::make_predictor(name, c);
}

// args: points per word, dimension, query words
void run(benchmark::State& state, const std::string& name, bool cached) {
  const int points = static_cast<int>(state.range(0)), dim = static_cast<int>(state.range(1));
  const int q = static_cast<int>(state.range(2));
  const grounding::SemanticPointCloud cloud = make_cloud(100, points, dim);
  auto p = predictor(name, cached);
  const std::vector<std::string> words = query_of(q);
  for (auto _ : state) benchmark::DoNotOptimize(p->predict(cloud, words));
  state.counters["words"] = 100;
  state.counters["points_per_word"] = points;
  state.counters["n"] = dim;
  state.counters["q"] = q;
}

void headline(benchmark::internal::Benchmark* b) { b->Args({100, 22, 3})->Unit(benchmark::kMicrosecond); }
void scaling(benchmark::internal::Benchmark* b) {
  for (int p : {10, 30, 100, 300, 1000}) b->Args({p, 22, 3});
  for (int n : {2, 5, 11, 22, 44}) b->Args({100, n, 3});
  for (int q : {1, 2, 4, 8}) b->Args({100, 22, q});
  b->Unit(benchmark::kMicrosecond);
}

void BM_Basic_Cached(benchmark::State& s) { run(s, "basic", true); }
void BM_Basic_Uncached(benchmark::State& s) { run(s, "basic", false); }
void BM_Enhanced_Cached(benchmark::State& s) { run(s, "enhanced", true); }
void BM_Enhanced_Uncached(benchmark::State& s) { run(s, "enhanced", false); }
void BM_Contextual_Cached(benchmark::State& s) { run(s, "contextual", true); }
void BM_Contextual_Uncached(benchmark::State& s) { run(s, "contextual", false); }

BENCHMARK(BM_Basic_Cached)->Apply(headline);
BENCHMARK(BM_Basic_Uncached)->Apply(headline);
BENCHMARK(BM_Enhanced_Cached)->Apply(headline);
BENCHMARK(BM_Enhanced_Uncached)->Apply(headline);
BENCHMARK(BM_Contextual_Cached)->Apply(headline);
BENCHMARK(BM_Contextual_Uncached)->Apply(headline);

void BM_Scaling_Basic_Uncached(benchmark::State& s) { run(s, "basic", false); }
void BM_Scaling_Contextual_Uncached(benchmark::State& s) { run(s, "contextual", false); }
BENCHMARK(BM_Scaling_Basic_Uncached)->Apply(scaling);
BENCHMARK(BM_Scaling_Contextual_Uncached)->Apply(scaling);

// Recognition of a 20-object scene after a cached contextual prediction.
void BM_Recognize20(benchmark::State& state) {
  const grounding::SemanticPointCloud cloud = make_cloud(100, 100, 22);
  auto p = predictor("contextual", true);
  const inference::Prediction pred = p->predict(cloud, query_of(3));
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<features::SceneObject> scene;
  for (int i = 0; i < 20; ++i) scene.push_back({"o", Eigen::VectorXd::NullaryExpr(22, [&] { return u(rng); }), {}});
  for (auto _ : state) benchmark::DoNotOptimize(inference::recognize(pred, cloud.schema(), scene));
}
BENCHMARK(BM_Recognize20)->Unit(benchmark::kMicrosecond);

// Context Detection alone: single linkage of one word's P points in n dimensions, 5 Gaussian clusters
// (σ = 0.03 per coordinate) around centres drawn in [0, 1]^n at least 0.5 apart (seed 3), cut at
// ω_max = 0.2, which gives the 5 clusters at every P and n here (counter "clusters").
void BM_SingleLinkage(benchmark::State& state) {
  const auto points = static_cast<Eigen::Index>(state.range(0)), dim = static_cast<Eigen::Index>(state.range(1));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.03);
  std::vector<Eigen::RowVectorXd> centres;
  while (centres.size() < 5) {
    const Eigen::RowVectorXd c = Eigen::RowVectorXd::NullaryExpr(dim, [&] { return u(rng); });
    if (std::all_of(centres.begin(), centres.end(), [&](const Eigen::RowVectorXd& o) { return (o - c).norm() >= 0.5; })) {
      centres.push_back(c);
    }
  }
  Eigen::MatrixXd x(points, dim);
  for (Eigen::Index i = 0; i < points; ++i) {
    x.row(i) = centres[static_cast<std::size_t>(i % 5)] + Eigen::RowVectorXd::NullaryExpr(dim, [&] { return g(rng); });
  }
  std::vector<std::size_t> labels;
  for (auto _ : state) {
    labels = inference::cluster_points(x, 0.2, inference::Linkage::single);
    benchmark::DoNotOptimize(labels.data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["n"] = static_cast<double>(dim);
  state.counters["clusters"] = static_cast<double>(*std::max_element(labels.begin(), labels.end()) + 1);
}
BENCHMARK(BM_SingleLinkage)
    ->ArgNames({"points", "n"})
    ->ArgsProduct({{1000, 10000, 100000}, {3, 8, 15}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
