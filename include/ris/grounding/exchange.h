// Import and export of a Semantic Point Cloud as JSON and CSV.
//
// JSON: {"format": "ris-semantic-point-cloud", "version": 1, "schema": [FeatureDef...],
//        "pushes": [{"id": 1, "words": ["red", "square"], "features": [..], "source": "", "time": "", "image": ""}]}
// CSV:  a header line "id,time,source,image,words,<feature names...>", one row per push; words are separated by
//       single spaces inside their field; fields holding a comma, a quote or a newline are quoted ("" escapes a quote).
//       The CSV carries feature names but not units or ranges: importing it keeps the target's schema, or gives an
//       identity schema with the CSV's names.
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

#include "ris/grounding/semantic_point_cloud.h"

namespace ris::grounding {

/// Writes `cloud` as JSON, one schema entry and one push per line. Throws InputError if a text is not UTF-8.
void export_json(const SemanticPointCloud& cloud, std::ostream& out);
/// Writes `cloud` as CSV (LF line ends).
void export_csv(const SemanticPointCloud& cloud, std::ostream& out);
/// Reads a cloud written by export_json (or by hand); `options` applies to every push.
SemanticPointCloud import_json(std::istream& in, const PushOptions& options = {});
/// Reads a cloud written by export_csv (or by a spreadsheet); the schema is the identity with the CSV's names.
SemanticPointCloud import_csv(std::istream& in, const PushOptions& options = {});

/// Chooses the format from the extension (.json or .csv, any case); throws InputError for another extension or
/// an unreadable or unwritable file, and prefixes import errors with the path. Export writes a temporary file
/// next to `path` and renames it, so a failed export leaves no partial file.
void export_file(const SemanticPointCloud& cloud, const std::filesystem::path& path);
SemanticPointCloud import_file(const std::filesystem::path& path, const PushOptions& options = {});

}  // namespace ris::grounding
