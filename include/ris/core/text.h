// Splitting text into lower-case words, for commands typed or heard.
#pragma once

#include <cctype>
#include <string>
#include <string_view>
#include <vector>

namespace ris {

/// The words of `text`, lower-cased: runs of letters, of the characters in `also`, and (with `digits`) of
/// digits; everything else separates words.
inline std::vector<std::string> lowercase_words(const std::string& text, std::string_view also = "'", bool digits = false) {
  std::vector<std::string> out;
  std::string w;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalpha(c) || (digits && std::isdigit(c)) || also.find(ch) != std::string_view::npos) {
      w += char(std::tolower(c));
    } else if (!w.empty()) {
      out.push_back(w);
      w.clear();
    }
  }
  if (!w.empty()) out.push_back(w);
  return out;
}

/// `words` joined by single spaces ("red large circle").
inline std::string join_words(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) (out += out.empty() ? "" : " ") += w;
  return out;
}

}  // namespace ris
