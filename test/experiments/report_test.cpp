// The spatial experiment's tables and figures in the thesis' layout.
#include "ris/experiments/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/test_util.h"

namespace ris::experiments {
namespace {

// A table whose cell (r, c) predicts (10 r + c, 100 + c) with an RSS of (r, c), top-bottom undefined and the
// left-left cell without test samples.
SpatialTable numbered_table(const std::string& possessive) {
  SpatialTable t;
  t.possessive = possessive;
  const std::size_t n = spatial_words().size();
  t.cells.assign(n, std::vector<SpatialTableCell>(n));
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) {
      SpatialTableCell& cell = t.cells[r][c];
      cell.defined = true;
      cell.predicted = {10.0 * double(r) + double(c), 100.0 + double(c)};
      cell.has_rss = true;
      cell.rss = {double(r), double(c)};
      cell.test_samples = 3;
    }
  t.cells[0][1].defined = t.cells[1][0].defined = false;
  t.cells[2][2].has_rss = false;
  t.cells[3][4].low_confidence = true;
  return t;
}

// The text of row `r` of a formatted table (line 0 is the header).
std::string row(const std::string& table, std::size_t r) {
  std::size_t start = 0;
  for (std::size_t k = 0; k < r; ++k) start = table.find('\n', start) + 1;
  return table.substr(start, table.find('\n', start) - start);
}

TEST(SpatialReport, TablesShowEachCellAndAStarWhereThereIsNone) {
  const auto& words = spatial_words();
  ASSERT_EQ(words.size(), 5u);
  const SpatialTable t = numbered_table("my");
  const std::string predicted = format_prediction_table(t);
  EXPECT_EQ(row(predicted, 0).rfind("my-", 0), 0u) << "the corner names the possessive";
  for (const auto& w : words) EXPECT_NE(row(predicted, 0).find(w), std::string::npos) << w;
  EXPECT_EQ(row(predicted, 1).rfind(words[0], 0), 0u);
  EXPECT_NE(row(predicted, 1).find("*"), std::string::npos) << "row 0, column 1 is undefined";
  EXPECT_NE(row(predicted, 3).find("22.0 , 102.0"), std::string::npos);
  EXPECT_NE(row(predicted, 4).find("34.0 , 104.0?"), std::string::npos) << "low confidence is marked";
  EXPECT_NE(row(predicted, 5).find("43.0 , 103.0"), std::string::npos);
  const std::string rss = format_rss_table(t);
  EXPECT_NE(row(rss, 4).find("3.0 , 4.0"), std::string::npos);
  EXPECT_EQ(row(rss, 4).find("?"), std::string::npos) << "the RSS table marks no confidence";
  EXPECT_NE(row(rss, 3).find("*"), std::string::npos) << "no test sample with both words";
  EXPECT_EQ(row(predicted, 3).find("*"), std::string::npos) << "but the prediction is there";
  EXPECT_EQ(row(format_prediction_table(numbered_table("")), 0).rfind("  ", 0), 0u) << "no possessive, no corner";
}

TEST(SpatialReport, WritesFiguresAndJsonScores) {
  SpatialParams p;
  p.config = spatial_thesis_config();
  const SpatialResult r = run_spatial(p);
  const auto dir = std::filesystem::temp_directory_path() / ("ris_spatial_" + std::to_string(::getpid()));
  const auto files = write_spatial_report(r, dir);
  EXPECT_EQ(files.size(), 3u * 4u + 1u);  // 7.5, 7.6, 7.7 and novel per predictor, report.md
  const cv::Mat fig = cv::imread((dir / "fig7_5_basic.png").string());
  ASSERT_FALSE(fig.empty());
  EXPECT_GT(fig.cols, 3 * 2 * p.image_size);
  const nlohmann::json j = r.to_json();
  for (const char* name : {"basic", "enhanced", "contextual"}) {
    ASSERT_TRUE(j["cell_score"].contains(name));
    EXPECT_EQ(j["cell_score"][name]["two_word"][1], 9);
    EXPECT_EQ(j["cell_score"][name]["possessive"][1], 18);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ris::experiments
