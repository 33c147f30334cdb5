#include "ris/experiments/drawing.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "ris/core/error.h"
#include "ris/grounding/store.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

DrawingParams quick() {
  DrawingParams p;
  p.grid = false;
  p.comparison_seeds = 0;
  return p;
}

TEST(DrawingDataset, SevenWordsFromThreeValuesEachAndTheTwelveMeasuredFeatures) {
  const auto samples = make_drawing_dataset(quick());
  ASSERT_EQ(samples.size(), 300u);
  std::set<std::string> seen;
  for (const auto& s : samples) {
    ASSERT_EQ(s.words.size(), 7u);
    for (std::size_t slot = 0; slot < 7; ++slot) {
      const auto& values = drawing_slots()[slot];
      EXPECT_NE(std::find(values.begin(), values.end(), s.words[slot]), values.end()) << s.words[slot];
      seen.insert(s.words[slot]);
    }
    ASSERT_EQ(s.features.size(), 12);
    EXPECT_TRUE(s.features.allFinite());
    // The position words match the measured centroid (1 % noise keeps each figure in its third).
    const double y = s.features[0], x = s.features[1];
    if (s.words[0] == "top") {
      EXPECT_LT(y, 100.0 / 3) << y;
    }
    if (s.words[0] == "bottom") {
      EXPECT_GT(y, 200.0 / 3) << y;
    }
    if (s.words[1] == "left") {
      EXPECT_LT(x, 100.0 / 3) << x;
    }
    if (s.words[1] == "right") {
      EXPECT_GT(x, 200.0 / 3) << x;
    }
    if (s.words[3] == "green") {
      EXPECT_NEAR(s.features[2], 120.0, 15.0);
    }
    if (s.words[6] == "box" && s.words[5] == "fat") {
      EXPECT_GT(s.features[6], 0.9) << "a fat box is nearly square";
    }
  }
  EXPECT_EQ(seen.size(), 21u);  // every word used
  // Same seed, same data; another seed, other data.
  const auto again = make_drawing_dataset(quick());
  EXPECT_EQ(again[17].features, samples[17].features);
  DrawingParams other = quick();
  other.seed = 2;
  EXPECT_NE(make_drawing_dataset(other)[17].features, samples[17].features);
}

TEST(DrawingExperiment, TheFourThesisQueriesAreDrawnWithinTheFigures) {
  DrawingParams p = quick();
  const DrawingResult r = run_drawing(p);  // basic (the thesis') and contextual (ris')
  ASSERT_EQ(r.thesis_queries.size(), 8u);
  for (const auto& q : r.thesis_queries) {
    SCOPED_TRACE(q.predictor + ": " + q.words[0] + " " + q.words[1]);
    // The drawing matches the prediction, whichever predictor made it.
    EXPECT_LT(q.result.mean_error, 0.05);
    EXPECT_LT(q.result.mean_shape_error, 0.05);
    // ris' predictor puts every query in its region with bounded unnamed features; the basic one's
    // predictions fall on the thirds' borders (README).
    if (q.predictor == "contextual") {
      EXPECT_TRUE(q.in_region);
      EXPECT_TRUE(q.bounded);
    }
  }
  const auto j = drawing_summary_json(r);
  EXPECT_EQ(j["thesis_queries"].size(), 8u);
}

TEST(DrawingExperiment, ReportWritesFiguresModelsAndTheStore) {
  DrawingParams p = quick();
  p.predictors = {"basic"};
  p.samples = 60;
  p.comparison_seeds = 1;
  const DrawingResult r = run_drawing(p);
  ASSERT_EQ(r.comparison.size(), 4u);
  for (const auto& c : r.comparison) {
    EXPECT_EQ(c.threshold, std::max(c.ga_final, c.cmaes_final));
    EXPECT_LT(c.threshold, 1.0) << "both optimizers draw something close to the target";
    // At least one generation of the population (30) past the initial one to get there.
    EXPECT_GE(c.ga_evaluations, 30u);
    EXPECT_GE(c.cmaes_evaluations, 30u);
    EXPECT_GT(c.ga_seconds, 0.0);
  }
  test::TempDir dir;
  const auto files = write_drawing_report(r, dir.path());
  for (const char* name : {"report.md", "fig7_2_basic.png", "basic_top_blue.png", "basic_top_blue.svg",
                           "basic_top_blue_stroke.json", "basic_top_blue_features.json", "drawing.db"})
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  grounding::Store store(dir / "drawing.db", {.create_if_missing = false, .read_only = true});
  EXPECT_EQ(store.cloud().pushes().size(), 60u);
  EXPECT_EQ(store.cloud().schema()[0].name, "centroid_y");
}

TEST(DrawingParams, BadValuesAreNamed) {
  using test::with;
  RIS_EXPECT_THROW_MSG(with<DrawingParams>([](auto& p) { p.samples = 3; }).validate(), InputError, "samples = 3");
  RIS_EXPECT_THROW_MSG(with<DrawingParams>([](auto& p) { p.predictors = {"oracle"}; }).validate(), InputError, "oracle");
  RIS_EXPECT_THROW_MSG(with<DrawingParams>([](auto& p) { p.noise = 0.5; }).validate(), InputError, "noise = 0.5");
}

TEST(DrawingParams, JsonRoundTripsAndNamesBadFields) {
  const auto q = test::expect_json_round_trip<DrawingParams>(
      {{"seed", 4}, {"samples", 50}, {"image_size", 64}, {"noise", 0.02}, {"predictors", {"enhanced"}},
       {"config", {{"enhanced", {{"linkage", "centroid"}}}}},
       {"reconstruction", {{"optimizer", "cmaes"}, {"ga", {{"crossover", "uniform"}}}}}, {"grid", false},
       {"comparison_seeds", 0}});
  EXPECT_EQ(q.config.enhanced.linkage, inference::Linkage::centroid);
  EXPECT_EQ(q.reconstruction.optimizer, evolution::Optimizer::cmaes);
  EXPECT_EQ(q.reconstruction.ga.crossover, evolution::Crossover::uniform);
  RIS_EXPECT_THROW_MSG(DrawingParams::from_json({{"grid", "yes"}}), InputError,
                       "drawing.grid: expected true or false, got 'yes'");
  RIS_EXPECT_THROW_MSG(DrawingParams::from_json({{"reconstruction", {{"optimiser", "ga"}}}}), InputError,
                       "drawing.reconstruction.optimiser", "unknown field 'optimiser'");
  RIS_EXPECT_THROW_MSG(DrawingParams::from_json({{"predictors", {"oracle"}}}), InputError,
                       "unknown predictor 'oracle'");
}

}  // namespace
}  // namespace ris::experiments
