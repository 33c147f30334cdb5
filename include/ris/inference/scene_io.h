// A scene of candidate objects from a file, for recognition (ris recognize --scene).
//
// JSON: an array (or {"objects": [...]}) of {"label": "cup", "features": [...], "position": [x, y, z]}, the
// label and the position optional. CSV (RFC 4180, by the file's .csv extension): label, the features, and
// optionally x, y, z per record; a first record whose label is "label" is a header, a record whose label starts
// with '#' a comment.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "ris/inference/recognition.h"

namespace ris::inference {

/// The objects of a scene file, each with `dimension` features. Throws InputError naming the file, the object
/// or line, and what is wrong (a missing or non-finite number, a wrong count, a position without 3 values).
std::vector<features::SceneObject> read_scene(const std::filesystem::path& path, std::size_t dimension);

}  // namespace ris::inference
