#include "ris/experiments/report.h"

#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"

namespace ris::experiments {

namespace {

std::string table(const SpatialTable& t, bool rss) {
  const auto& names = spatial_words();
  const std::string corner = t.possessive.empty() ? "" : t.possessive + "-";
  std::string s = fmt::format("{:<10}", corner);
  for (const std::string& c : names) s += fmt::format("| {:^15} ", c);
  s += "\n";
  for (std::size_t r = 0; r < names.size(); ++r) {
    s += fmt::format("{:<10}", names[r]);
    for (std::size_t c = 0; c < names.size(); ++c) {
      const SpatialTableCell& cell = t.cells[r][c];
      std::string v = "*";
      if (cell.defined && (!rss || cell.has_rss)) {
        const Eigen::Vector2d& p = rss ? cell.rss : cell.predicted;
        v = fmt::format("{:.1f} , {:.1f}", p.x(), p.y());
        if (!rss && cell.low_confidence) v += "?";
      }
      s += fmt::format("| {:^15} ", v);
    }
    s += "\n";
  }
  return s;
}

std::string title(const SpatialVariantResult& v, const SpatialTable& t) {
  if (!v.possessive) return fmt::format("Table 7.1 layout, {} predictor: predicted (x, y) for word-word queries", v.predictor);
  return fmt::format("Table {} layout, {} predictor: predicted (x, y) for {}-word-word queries",
                     t.possessive == "my" ? "7.3" : "7.4", v.predictor, t.possessive);
}

// One 3×3 figure: a cell per area query, laid out as the areas (top row = top).
cv::Mat draw_figure(const SpatialVariantResult& v, const std::string& prefix, int image_size) {
  constexpr int kScale = 2, kGap = 6, kHeader = 22;
  const int cell = image_size * kScale;
  cv::Mat fig(kHeader + 3 * cell + 4 * kGap, 3 * cell + 4 * kGap, CV_8UC3, cv::Scalar(60, 60, 60));
  for (const SpatialQuery& q : v.queries) {
    const bool mine = prefix.empty() ? true : q.words.front() == prefix;
    if (!mine) continue;
    // The query's position in the figure follows its words (as in Figures 7.5–7.7), not the mirrored area.
    const int shown_column = prefix == "your" ? 2 - q.column : q.column;
    const int x0 = kGap + shown_column * (cell + kGap), y0 = kHeader + kGap + (2 - q.row) * (cell + kGap);
    cv::Mat roi = fig(cv::Rect(x0, y0, cell, cell));
    roi.setTo(cv::Scalar(0, 0, 0));
    // Dotted area margins.
    for (int k = 1; k < 3; ++k) {
      const int m = k * cell / 3;
      for (int t = 0; t < cell; t += 6) {
        cv::line(roi, {m, t}, {m, std::min(t + 2, cell - 1)}, cv::Scalar(128, 128, 128));
        cv::line(roi, {t, m}, {std::min(t + 2, cell - 1), m}, cv::Scalar(128, 128, 128));
      }
    }
    const double px = q.predicted.x() * kScale, py = (image_size - q.predicted.y()) * kScale;
    const bool inside = std::isfinite(px) && std::isfinite(py) && px >= 0 && px <= cell && py >= 0 && py <= cell;
    if (inside) {
      cv::circle(roi, cv::Point(static_cast<int>(px), static_cast<int>(py)), 5 * kScale, cv::Scalar(255, 255, 255),
                 cv::FILLED, cv::LINE_AA);
    } else {
      // Off the canvas: an arrow from the centre toward the predicted point.
      const cv::Point2d c(cell / 2.0, cell / 2.0);
      cv::Point2d d(px - c.x, py - c.y);
      const double len = std::hypot(d.x, d.y);
      if (std::isfinite(len) && len > 0) d *= (cell / 2.0 - 6) / len;
      cv::arrowedLine(roi, c, c + d, cv::Scalar(255, 255, 255), 2, cv::LINE_AA, 0, 0.2);
    }
    cv::rectangle(fig, cv::Rect(x0 - 2, y0 - 2, cell + 4, cell + 4),
                  q.right ? cv::Scalar(60, 200, 60) : cv::Scalar(60, 60, 230), 2);
    std::string label;
    for (std::size_t i = 0; i < q.words.size(); ++i) label += (i ? "-" : "") + q.words[i];
    cv::putText(roi, label, {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
    cv::putText(roi, fmt::format("{:.1f}, {:.1f}", q.predicted.x(), q.predicted.y()), {4, cell - 6},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
  }
  int right = 0, of = 0;
  for (const SpatialQuery& q : v.queries) {
    if (prefix.empty() || q.words.front() == prefix) of++, right += q.right;
  }
  cv::putText(fig, fmt::format("{} predictor{}: {}/{} right", v.predictor, prefix.empty() ? "" : ", " + prefix, right, of),
              {kGap, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return fig;
}

}  // namespace

std::string format_prediction_table(const SpatialTable& t) { return table(t, false); }
std::string format_rss_table(const SpatialTable& t) { return table(t, true); }

std::string format_cell_scores(const SpatialResult& r) {
  std::string s = fmt::format("Cell score (seed {}):\n", r.params.seed);
  for (std::size_t i = 0; i < r.two_word.size(); ++i) {
    s += fmt::format("  {:<11} two-word {}/{}   possessive (my + your) {}/{}   novel combinations {}/{}\n",
                     r.two_word[i].predictor, r.two_word[i].right(), r.two_word[i].of(), r.possessive[i].right(),
                     r.possessive[i].of(), r.novel[i].right(), r.novel[i].of());
  }
  return s;
}

std::string format_markdown(const SpatialResult& r, const std::vector<std::string>& figures) {
  std::string s = "# Spatial language, synthetic test (thesis 7.3.1)\n\n";
  s += fmt::format("Seed {}, {} samples per variant, {:.0f} % taught, {} tested. Run time {:.2f} s.\n\n", r.params.seed,
                   r.params.samples, 100 * r.params.train_fraction,
                   r.params.samples - std::lround(r.params.train_fraction * r.params.samples), r.seconds);
  s += "## Cell score\n\n| predictor | two-word (of 9) | possessive, my + your (of 18) | novel combinations (of 9) |\n"
       "|---|---|---|---|\n";
  for (std::size_t i = 0; i < r.two_word.size(); ++i) {
    s += fmt::format("| {} | {} | {} | {} |\n", r.two_word[i].predictor, r.two_word[i].right(), r.possessive[i].right(),
                     r.novel[i].right());
  }
  s += "\nThesis: basic 7 of 9, enhanced 12 of 18. Novel combinations (beyond the thesis): each two-word area query "
       "asked of a cloud taught without any sample of that combination. A `?` marks a low-confidence prediction.\n";
  for (const auto* variants : {&r.two_word, &r.possessive}) {
    for (const SpatialVariantResult& v : *variants) {
      for (const SpatialTable& t : v.tables) {
        s += "\n## " + title(v, t) + "\n\n```\n" + format_prediction_table(t) + "```\n";
        s += fmt::format("\nRSS (Table 7.2 layout, Eq. 7.1) against the test samples with those words:\n\n```\n{}```\n",
                         format_rss_table(t));
      }
    }
  }
  s += "\n## Figures (7.5: two-word; 7.6: my; 7.7: your)\n\n";
  for (const std::string& f : figures) s += fmt::format("![{}]({})\n", f, f);
  s += "\nConfiguration:\n\n```json\n" + r.params.config.to_json().dump(2) + "\n```\n";
  return s;
}

std::vector<std::filesystem::path> write_spatial_report(const SpatialResult& r, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("cannot create the report folder '" + dir.string() + "': " + ec.message());
  std::vector<std::filesystem::path> written;
  std::vector<std::string> names;
  auto save = [&](const cv::Mat& image, const std::string& name) {
    const std::filesystem::path p = dir / name;
    if (!cv::imwrite(p.string(), image)) throw InputError("cannot write the figure '" + p.string() + "'");
    written.push_back(p);
    names.push_back(name);
  };
  for (const SpatialVariantResult& v : r.two_word) save(draw_figure(v, "", r.params.image_size), "fig7_5_" + v.predictor + ".png");
  for (const SpatialVariantResult& v : r.novel) save(draw_figure(v, "", r.params.image_size), "novel_" + v.predictor + ".png");
  for (const SpatialVariantResult& v : r.possessive) {
    save(draw_figure(v, "my", r.params.image_size), "fig7_6_" + v.predictor + ".png");
    save(draw_figure(v, "your", r.params.image_size), "fig7_7_" + v.predictor + ".png");
  }
  const std::filesystem::path md = dir / "report.md";
  std::ofstream out(md);
  out << format_markdown(r, names);
  if (!out) throw InputError("cannot write the report '" + md.string() + "'");
  written.push_back(md);
  return written;
}

}  // namespace ris::experiments
