// The recognizer's grammar, generated from the command templates and the current dictionary (the thesis'
// fixed corpus was a "temporal hack", 7.3.2): regenerate it whenever a word is taught.
#pragma once

#include <string>
#include <vector>

namespace ris::speech {

/// The robot's commands (thesis 3.3): "this is a|the <words>", "touch a|the <words> [and a|the <words>]",
/// "imagine a|the <words>", and the answers "yes" / "no". Words are lower-case letters (apostrophes allowed).
struct CommandGrammar {
  std::vector<std::string> words;        ///< The dictionary: the words a description may use.
  int max_description_words = 4;         ///< Words per description [count].
  /// JSGF text. Throws InputError for an empty dictionary or a word with other characters (naming it).
  std::string jsgf() const;
};

/// A word the grammar can hold: lower-case letters, apostrophes allowed ("don't").
bool speakable(const std::string& word);

/// Words of `text` (lower-cased, split on spaces and punctuation).
std::vector<std::string> words_of(const std::string& text);
/// The template words every grammar has ("this", "is", "a", "the", "touch", "and", "imagine", "yes", "no").
const std::vector<std::string>& command_words();

/// Word error rate: (substitutions + deletions + insertions) / reference words, by edit distance on words.
double word_error_rate(const std::vector<std::string>& reference, const std::vector<std::string>& hypothesis);
/// The edit distance itself [words].
int word_errors(const std::vector<std::string>& reference, const std::vector<std::string>& hypothesis);

}  // namespace ris::speech
