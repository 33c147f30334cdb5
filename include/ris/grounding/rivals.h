// Which words a person uses instead of each other: "red" or "green", "circle" or "square". Read from the teachings
// alone, with no list of colours or shapes: two words are rivals when no push ever held both, yet some word was
// taught with each ("large" with "red" and with "green"). A word never taught with any other has no rivals.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ris/grounding/semantic_point_cloud.h"

namespace ris::grounding {

/// Per word of the cloud, its rivals, sorted. Every word of the cloud has an entry.
std::map<std::string, std::vector<std::string>> word_rivals(const SemanticPointCloud& cloud);

}  // namespace ris::grounding
