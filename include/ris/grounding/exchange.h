// Import and export of a Semantic Point Cloud as JSON and CSV.
//
// JSON: {"format": "ris-semantic-point-cloud", "version": 1, "schema": [FeatureDef...],
//        "pushes": [{"id": 1, "words": ["red", "square"], "features": [..], "source": "", "time": "", "image": ""}]}
// CSV:  a header line "id,time,source,image,words,<feature names...>", one row per push; words are separated by
//       single spaces inside their field; fields holding a comma, a quote or a newline are quoted ("" escapes a quote).
//       The CSV carries feature names but not units or ranges: importing it keeps the target's schema, or gives an
//       identity schema with the CSV's names.
// Import errors throw InputError naming the line (CSV) or the push index (JSON) and the bad field.
#pragma once

#include <filesystem>
#include <iosfwd>

#include "ris/grounding/semantic_point_cloud.h"

namespace ris::grounding {

void export_json(const SemanticPointCloud& cloud, std::ostream& out);
void export_csv(const SemanticPointCloud& cloud, std::ostream& out);
SemanticPointCloud import_json(std::istream& in, const PushOptions& options = {});
SemanticPointCloud import_csv(std::istream& in, const PushOptions& options = {});

/// Chooses the format from the extension (.json or .csv); throws InputError for another extension or an
/// unreadable file.
void export_file(const SemanticPointCloud& cloud, const std::filesystem::path& path);
SemanticPointCloud import_file(const std::filesystem::path& path, const PushOptions& options = {});

}  // namespace ris::grounding
