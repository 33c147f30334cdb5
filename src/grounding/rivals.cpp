#include "ris/grounding/rivals.h"

#include <set>

namespace ris::grounding {

std::map<std::string, std::vector<std::string>> word_rivals(const SemanticPointCloud& cloud) {
  // Who was taught with whom.
  std::map<std::string, std::set<std::string>> with;
  for (const auto& w : cloud.words()) with[w];
  for (const Push& p : cloud.pushes())
    for (const auto& a : p.words)
      for (const auto& b : p.words)
        if (a != b) with[a].insert(b);
  std::map<std::string, std::vector<std::string>> rivals;
  for (const auto& [w, companions] : with) {
    auto& out = rivals[w];
    for (const auto& [r, theirs] : with) {
      if (r == w || companions.count(r)) continue;
      for (const auto& c : theirs)
        if (companions.count(c)) {
          out.push_back(r);
          break;
        }
    }
  }
  return rivals;
}

}  // namespace ris::grounding
