#include "ris/experiments/spatial.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ris/core/error.h"
#include "ris/experiments/report.h"
#include "support/test_util.h"

using namespace ris;
using namespace ris::experiments;

TEST(SpatialDataset, SameSeedSameDataOtherSeedOtherData) {
  SpatialParams p;
  const SpatialDataset a = make_spatial_dataset(p, true), b = make_spatial_dataset(p, true);
  ASSERT_EQ(a.train.size(), 210u);
  ASSERT_EQ(a.test.size(), 90u);
  for (std::size_t i = 0; i < a.train.size(); ++i) {
    EXPECT_EQ(a.train[i].x, b.train[i].x);
    EXPECT_EQ(a.train[i].words, b.train[i].words);
  }
  p.seed = 2;
  EXPECT_NE(make_spatial_dataset(p, true).train[0].x, a.train[0].x);
}

TEST(SpatialDataset, WordsFollowTheMeasuredThirdsAndMirrorForYour) {
  SpatialParams p;
  const SpatialDataset d = make_spatial_dataset(p, true);
  int mine = 0, yours = 0;
  for (const SpatialSample& s : d.train) {
    ASSERT_EQ(s.words.size(), 3u);
    EXPECT_GE(s.x, p.circle_radius - 0.5);
    EXPECT_LE(s.x, p.image_size - p.circle_radius + 0.5);
    const char* vertical[3] = {"bottom", "middle", "top"};
    const char* horizontal[3] = {"left", "middle", "right"};
    EXPECT_EQ(s.row, std::min(2, static_cast<int>(3 * s.y / p.image_size)));
    EXPECT_EQ(s.words[1], vertical[s.row]);
    const int described = s.possessive == "your" ? 2 - s.column : s.column;
    EXPECT_EQ(s.words[2], horizontal[described]);
    (s.possessive == "my" ? mine : yours)++;
  }
  // A fair coin over 210 samples.
  EXPECT_GT(mine, 70);
  EXPECT_GT(yours, 70);
}

TEST(SpatialDataset, BothVariantsShareTheImages) {
  const SpatialParams p;
  const SpatialDataset two = make_spatial_dataset(p, false), mine = make_spatial_dataset(p, true);
  for (std::size_t i = 0; i < two.train.size(); ++i) {
    EXPECT_EQ(two.train[i].x, mine.train[i].x);
    EXPECT_EQ(two.train[i].y, mine.train[i].y);
  }
}

TEST(SpatialDataset, CentroidIsMeasuredFromThePixels) {
  SpatialParams p;
  const SpatialDataset d = make_spatial_dataset(p, false);
  double worst = 0.0;
  for (const SpatialSample& s : d.train) {
    worst = std::max(worst, std::hypot(s.x - s.drawn_x, s.y - s.drawn_y));
    EXPECT_EQ(s.words.size(), 2u);
  }
  // A rasterized radius-5 disc: its pixel centroid is within a fraction of a pixel of the drawn centre.
  EXPECT_LT(worst, 0.35);
  EXPECT_GT(worst, 0.0);  // measured, not copied
}

TEST(SpatialExperiment, CellScoresOverTwentySeedsReachTheIssueFigures) {
  // The foundation issue's figures, seeds 1..20 at the documented parameters: basic median >= 7/9 (the
  // thesis), enhanced median >= 12/18 (the thesis), contextual 18/18 in at least 19 seeds and 9/9.
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = 1; s <= 20; ++s) seeds.push_back(s);
  const SpatialSweep sweep = run_spatial_sweep(SpatialParams{}, seeds);
  ASSERT_EQ(sweep.predictors, (std::vector<std::string>{"basic", "enhanced", "contextual"}));
  const nlohmann::json j = sweep.to_json()["predictors"];
  EXPECT_GE(j["basic"]["two_word_median"].get<double>(), 7.0);
  EXPECT_GE(j["enhanced"]["possessive_median"].get<double>(), 12.0);
  EXPECT_GE(j["contextual"]["possessive_perfect_seeds"].get<int>(), 19);
  EXPECT_EQ(j["contextual"]["two_word_perfect_seeds"].get<int>(), 20);
}

TEST(SpatialExperiment, EveryVariantHasItsQueries) {
  const SpatialResult r = run_spatial(SpatialParams{});
  ASSERT_EQ(r.two_word.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.two_word[i].of(), 9);
    EXPECT_EQ(r.possessive[i].of(), 18);
    EXPECT_EQ(r.novel[i].of(), 9);
  }
  EXPECT_EQ(r.two_word_cloud.pushes().size(), 210u);
  EXPECT_EQ(r.possessive_cloud.pushes().size(), 210u);
}

TEST(SpatialExperiment, TablesHaveTheThesisLayout) {
  SpatialParams p;
  p.config = spatial_thesis_config();
  p.predictors = {"basic"};
  const SpatialResult r = run_spatial(p);
  const SpatialTable& t = r.two_word[0].tables[0];
  ASSERT_EQ(t.cells.size(), 5u);
  // top-bottom and left-right are contradictory: "*".
  EXPECT_FALSE(t.cells[0][1].defined);
  EXPECT_FALSE(t.cells[2][3].defined);
  EXPECT_TRUE(t.cells[0][2].defined);
  // The table is symmetric for the basic predictor (the query is a set of words).
  EXPECT_NEAR(t.cells[0][2].predicted.x(), t.cells[2][0].predicted.x(), 1e-9);
  // The top-left RSS runs over the test samples described by both words.
  EXPECT_TRUE(t.cells[0][2].has_rss);
  EXPECT_GT(t.cells[0][2].test_samples, 0u);
  const std::string text = format_prediction_table(t);
  EXPECT_NE(text.find("middle"), std::string::npos);
  EXPECT_NE(text.find("*"), std::string::npos);
  ASSERT_EQ(r.possessive[0].tables.size(), 2u);
  EXPECT_EQ(r.possessive[0].tables[1].possessive, "your");
}

TEST(SpatialExperiment, BadParametersNameTheValue) {
  SpatialParams p;
  p.train_fraction = 1.5;
  RIS_EXPECT_THROW_MSG(run_spatial(p), InputError, "train_fraction");
  p = SpatialParams{};
  p.predictors = {"magic"};
  RIS_EXPECT_THROW_MSG(run_spatial(p), InputError, "unknown predictor 'magic'");
}

TEST(SpatialSweep, SummarizesEverySeed) {
  SpatialParams p;
  p.config = spatial_thesis_config();
  p.predictors = {"contextual"};
  std::size_t calls = 0;
  const SpatialSweep s = run_spatial_sweep(p, {1, 2}, [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(total, 2u);
    EXPECT_EQ(done, calls);
  });
  EXPECT_EQ(calls, 2u);
  ASSERT_EQ(s.two_word[0].size(), 2u);
  EXPECT_EQ(s.to_json()["predictors"]["contextual"]["possessive_perfect_seeds"], 2);
  EXPECT_NE(s.to_markdown().find("contextual"), std::string::npos);
}

TEST(SpatialParams, JsonRoundTripsAndNamesBadFields) {
  const auto q = test::expect_json_round_trip<SpatialParams>(
      {{"seed", 12}, {"samples", 120}, {"train_fraction", 0.6}, {"image_size", 90}, {"circle_radius", 4},
       {"predictors", {"basic", "contextual"}},
       {"config", {{"enhanced", {{"linkage", "centroid"}}}, {"contextual", {{"covariance", "full"}}}}}});
  EXPECT_EQ(q.config.enhanced.linkage, inference::Linkage::centroid);
  EXPECT_EQ(q.config.contextual.covariance, inference::CovarianceModel::full);
  // Left out, the predictors keep the experiment's thesis values.
  EXPECT_EQ(SpatialParams::from_json({{"seed", 2}}).config.enhanced.theta_min,
            spatial_thesis_config().enhanced.theta_min);
  RIS_EXPECT_THROW_MSG(SpatialParams::from_json({{"circle_radius", 4.5}}), InputError,
                       "spatial.circle_radius: expected an integer in [", "got 4.5");
  RIS_EXPECT_THROW_MSG(SpatialParams::from_json({{"config", {{"enhanced", {{"omega", 1}}}}}}), InputError,
                       "spatial.config.enhanced.omega", "unknown field 'omega'");
}
