// Tables and figures of the spatial-language experiment, in the layout of the thesis.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ris/experiments/spatial.h"

namespace ris::experiments {

/// Table 7.1 / 7.3 / 7.4 layout: predicted "x , y" per word pair, "*" for contradictory pairs.
std::string format_prediction_table(const SpatialTable& table);
/// Table 7.2 layout: RSS "x , y" per word pair, "*" where no test sample has both words.
std::string format_rss_table(const SpatialTable& table);
/// The cell scores of every predictor, one line each.
std::string format_cell_scores(const SpatialResult& result);
/// Everything above as Markdown, with the figures linked.
std::string format_markdown(const SpatialResult& result, const std::vector<std::string>& figure_files);

/// Writes the figures (Figures 7.5, 7.6, 7.7 per predictor: a 3×3 grid, one image per area query with a
/// circle at the predicted point and dotted area margins; a green frame when right, red when wrong) and
/// report.md into `dir` (created). Returns the paths written.
std::vector<std::filesystem::path> write_spatial_report(const SpatialResult& result, const std::filesystem::path& dir);

}  // namespace ris::experiments
