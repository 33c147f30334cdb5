#include "ris/speech/grammar.h"

#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <set>

#include "ris/core/error.h"
#include "ris/core/text.h"

namespace ris::speech {

const std::vector<std::string>& command_words() {
  static const std::vector<std::string> w = {"this", "is", "a", "the", "touch", "and", "imagine", "yes", "no"};
  return w;
}

bool speakable(const std::string& word) {
  return !word.empty() && std::all_of(word.begin(), word.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '\''; });
}

std::vector<std::string> words_of(const std::string& text) { return lowercase_words(text, "'"); }

std::string CommandGrammar::jsgf() const {
  if (max_description_words < 1 || max_description_words > 8)
    throw InputError(fmt::format("grammar: max_description_words = {} must be in 1..8", max_description_words));
  std::set<std::string> dict;
  for (const auto& w : words) {
    if (!speakable(w))
      throw InputError(fmt::format("grammar: the word '{}' must be lower-case letters to be spoken", w));
    dict.insert(w);
  }
  if (dict.empty()) throw InputError("grammar: the dictionary is empty; teach a word first");
  std::string alternatives;
  for (const auto& w : dict) alternatives += (alternatives.empty() ? "" : " | ") + w;
  // A description is 1..max words of the dictionary.
  std::string description = "<word>";
  for (int k = 1; k < max_description_words; ++k) description += " [<word>";
  for (int k = 1; k < max_description_words; ++k) description += "]";
  return fmt::format(
      "#JSGF V1.0;\n"
      "grammar ris;\n"
      "public <command> = <teach> | <touch> | <imagine> | <answer>;\n"
      "<teach> = this is <article> <description>;\n"
      "<touch> = touch <article> <description> [and <article> <description>];\n"
      "<imagine> = imagine <article> <description>;\n"
      "<answer> = yes | no;\n"
      "<article> = a | the;\n"
      "<description> = {};\n"
      "<word> = {};\n",
      description, alternatives);
}

int word_errors(const std::vector<std::string>& ref, const std::vector<std::string>& hyp) {
  std::vector<int> prev(hyp.size() + 1), curr(hyp.size() + 1);
  for (std::size_t j = 0; j <= hyp.size(); ++j) prev[j] = int(j);
  for (std::size_t i = 1; i <= ref.size(); ++i) {
    curr[0] = int(i);
    for (std::size_t j = 1; j <= hyp.size(); ++j)
      curr[j] = std::min({prev[j] + 1, curr[j - 1] + 1, prev[j - 1] + (ref[i - 1] == hyp[j - 1] ? 0 : 1)});
    std::swap(prev, curr);
  }
  return prev[hyp.size()];
}

double word_error_rate(const std::vector<std::string>& ref, const std::vector<std::string>& hyp) {
  if (ref.empty()) throw InputError("word error rate: empty reference");
  return double(word_errors(ref, hyp)) / double(ref.size());
}

}  // namespace ris::speech
