// Import and export of a Semantic Point Cloud as JSON and CSV.
//
// JSON: {"format": "ris-semantic-point-cloud", "version": 1, "schema": [FeatureDef...],
//        "pushes": [{"id": 1, "words": ["red", "square"], "features": [..], "source": "", "time": "", "image": ""}]}
// CSV:  a header line "id,time,source,image,words,<features...>", one row per push; words are separated by
//       single spaces inside their field; fields holding a comma, a quote or a newline are quoted ("" escapes a quote).
//       Each feature's header cell carries its schema entry: "hue (deg, 0..180, periodic)", "area (px^2, 0..307200)",
//       or the name alone for a feature without unit, of range 0..1 and not periodic (as a hand-written CSV has
//       it, which a store then describes with its own schema).
// Import errors throw InputError naming the line (CSV) or the push index (JSON) and the bad field.
//
// Numbers are written as the shortest text that reads back to the same double, so export then import is exact;
// non-finite numbers (NaN, inf, or text beyond the range of a double) are rejected on import. A push measured
// before the Feature Space grew keeps its shorter feature vector: a shorter "features" array in JSON, empty
// trailing feature cells in CSV; importing such a cloud needs PushOptions::allow_growth. Ids are kept (they must
// increase); a missing JSON "id" or an empty CSV id cell takes the next id. CSV import also accepts CRLF line
// ends, a UTF-8 byte order mark and blank lines.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>

#include "ris/grounding/semantic_point_cloud.h"

namespace ris::grounding {

/// Writes `cloud` as JSON, one schema entry and one push per line. Throws InputError if a text is not UTF-8.
void export_json(const SemanticPointCloud& cloud, std::ostream& out);
/// Writes `cloud` as CSV (LF line ends).
void export_csv(const SemanticPointCloud& cloud, std::ostream& out);
/// Reads a cloud written by export_json (or by hand); `options` applies to every push.
SemanticPointCloud import_json(std::istream& in, const PushOptions& options = {});
/// Reads a cloud written by export_csv (or by a spreadsheet), with the schema its header describes.
SemanticPointCloud import_csv(std::istream& in, const PushOptions& options = {});

/// The CSV header cell of a feature, and back (InputError for a cell that is neither a name nor
/// "name (unit, lo..hi[, periodic])", or whose range is not finite lo < hi).
std::string csv_feature_header(const features::FeatureDef& def);
features::FeatureDef parse_csv_feature_header(std::string_view cell);

/// Chooses the format from the extension (.json or .csv, any case); throws InputError for another extension or
/// an unreadable or unwritable file, and prefixes import errors with the path. Export writes a temporary file
/// next to `path` and renames it, so a failed export leaves no partial file.
void export_file(const SemanticPointCloud& cloud, const std::filesystem::path& path);
SemanticPointCloud import_file(const std::filesystem::path& path, const PushOptions& options = {});

}  // namespace ris::grounding
