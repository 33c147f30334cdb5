// The imagination loop: a token never shown, imagined from its words, drawn, seen and recognized as itself.
#include "ris/experiments/imagination_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "ris/core/error.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

class ImaginationLoop : public test::MujocoTest {};

// Three tokens left out in turn, in the realistic world: a circle and two squares, one of them yellow (the ink
// nearest the table's grey) and one small. Each drawing is found, its own description ranks first among the 20,
// and the imagined circle is round.
TEST_F(ImaginationLoop, ADrawingOfATokenNeverShownIsRecognizedAsItsOwnWords) {
  const test::TempDir dir;
  ImaginationLoopParams p;
  p.left_out = {"black_small_disc", "yellow_large_square", "green_small_square"};
  const ImaginationLoopResult r = run_imagination_loop(p, dir.path() / "k.db");
  ASSERT_EQ(r.tokens.size(), 3u);
  for (const auto& t : r.tokens) {
    EXPECT_TRUE(t.drawn) << t.token << ": " << t.reply;
    ASSERT_EQ(t.ranking.size(), 20u) << t.token << ": the camera found no drawing";
    EXPECT_EQ(t.rank, 1) << t.token << " was taken for " << t.ranking.front().first;
    EXPECT_TRUE(std::is_sorted(t.ranking.begin(), t.ranking.end(), [](const auto& a, const auto& b) { return a.second < b.second; }));
    std::cout << t.token << ": rank " << t.rank << ", circularity " << t.circularity << "\n";
  }
  // In the layout's order, not the order asked.
  EXPECT_TRUE(std::is_sorted(r.tokens.begin(), r.tokens.end(), [&](const ImaginedToken& a, const ImaginedToken& b) {
    const auto& all = sim::token_test_layout(p.seed).tokens;
    const auto at = [&](const std::string& n) { return std::find_if(all.begin(), all.end(), [&](const sim::Token& t) { return t.name == n; }); };
    return at(a.token) < at(b.token);
  }));
  const auto of = [&](const std::string& name) {
    return *std::find_if(r.tokens.begin(), r.tokens.end(), [&](const ImaginedToken& t) { return t.token == name; });
  };
  EXPECT_GE(of("black_small_disc").circularity, 0.85) << "the imagined circle";
  EXPECT_LT(of("yellow_large_square").circularity, 0.85) << "a square is not round";
  EXPECT_EQ(r.ranked_first(), 3);
  EXPECT_EQ(r.lowest_circle_circularity(), of("black_small_disc").circularity);
  const auto files = write_imagination_loop_report(r, dir.path() / "report");
  for (const char* f : {"report.md", "imagination_loop.png", "imagination_loop.json"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "report" / f)) << f;
}

TEST(ImaginationLoopParams, BadValuesAreNamed) {
  ImaginationLoopParams p;
  p.left_out = {"purple_huge_blob"};
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "purple_huge_blob");
  p = {};
  p.world = "moon";
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "moon");
  p = {};
  p.show_distance_max_m = 3;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "show distances");
  const ImaginationLoopParams q = ImaginationLoopParams::from_json(ImaginationLoopParams{}.to_json());
  EXPECT_TRUE(q.robot.drawing.fill);
  EXPECT_EQ(q.drawing_segmentation.method, vision::SegmentationMethod::canny);
}

}  // namespace
}  // namespace ris::experiments
