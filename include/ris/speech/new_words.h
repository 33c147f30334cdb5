// Words the robot has never heard (issue 17). A grammar-constrained recognizer hears only its grammar's words, so
// a word a person teaches by voice must be offered to it before it is said. ris offers the words of the domain
// people teach: the colours, shapes, sizes and materials of WordNet (Debian's wordnet-base), a few thousand words,
// each weighted by its frequency in English (the unigram of the language model pocketsphinx-en-us ships). The
// recognizer then proposes a word of that domain for the unknown stretch; the person confirms it, rejects it for
// the next one, or spells the word, letter by letter, and the spelling is matched to the dictionaries (or taken
// as it is, for names, invented words and words of other languages that no dictionary has).
//
// Why not a phone loop: PocketSphinx's phone loop over the unknown stretch, then the nearest CMU pronunciation,
// found 1 of the 60 published words (README); a slot of the 20,000 most frequent English words, 14 to 36.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace ris::speech {

/// What a word of the domain names.
enum class Domain { colour, shape, size, material };
std::string to_string(Domain d);

/// The domain's words from WordNet 3.0's database files (data.noun, data.adj):
///  - colours: the nouns under "color" (the visual attribute, every hyponym), the adjectives derived from them,
///    and the adjectives clustered around "chromatic" and "achromatic";
///  - shapes: the nouns of WordNet's lexicographer file noun.shape, and the adjectives derived from them;
///  - sizes: the adjectives clustered around the heads whose attribute is "size" ("large", "small");
///  - materials: the nouns under "material", "fabric", "alloy", "metallic element" and (two levels) "solid", the
///    adjectives derived from them, those clustered around "metallic" and "woody", and the relational adjectives
///    glossed "made of", "made from" or "consisting of".
/// Only one-word entries of letters (and apostrophes) are kept, lower-cased ("Teflon" → teflon, the symbol "Au" →
/// au: VoiceSession offers words of three letters or more), and not the roots colour, material and solid
/// themselves.
class DomainLexicon {
 public:
  /// Reads the database in `wordnet_dir`. Throws EnvironmentError naming the file when it cannot be read (install
  /// wordnet-base), InputError naming the line when a line is not WordNet's format.
  explicit DomainLexicon(const std::string& wordnet_dir = default_dir());
  /// Debian's: /usr/share/wordnet.
  static const std::string& default_dir();
  /// The default directory's, read once per process (about a second).
  static const DomainLexicon& wordnet();

  /// Every word of the domain, sorted, each once.
  const std::vector<std::string>& words() const { return words_; }
  /// The domains `word` is in (a word may be in several: "olive", "copper"); none when it is in none.
  std::vector<Domain> domains(const std::string& word) const;
  bool contains(const std::string& word) const { return domains_.count(word) > 0; }
  /// Whether WordNet has `word` as an adjective (of any domain: "medium", "happy").
  bool adjective(const std::string& word) const { return adjectives_.count(word) > 0; }

 private:
  std::map<std::string, std::vector<Domain>> domains_;
  std::set<std::string> adjectives_;
  std::vector<std::string> words_;
};

/// How a new word is weighed in the grammar.
struct WordPriorParams {
  /// The language model whose unigrams weigh the words (pocketsphinx-en-us's).
  std::string language_model = "/usr/share/pocketsphinx/model/en-us/en-us.lm.bin";
  /// The exponent on a word's share of the candidates' unigram mass, in [0, 1]: 0 weighs every word alike, 1 by
  /// its frequency. Chosen on en-us+f2 (0.3: 42 of 60 first, against 41 at 0 and 36 at 0.6).
  double exponent = 0.3;
};

/// Each of `words`' probability in the grammar's new-word slot: (u(w) / Σ u)^exponent, where u is the unigram
/// probability in the language model (a word the model lacks gets its smallest). Throws EnvironmentError naming
/// the model when it cannot be read, InputError for an exponent out of [0, 1] or no words.
std::map<std::string, double> word_priors(const std::vector<std::string>& words, const WordPriorParams& params = {});

/// The `count` most probable words of the language model (its unigrams), most probable first: only words of
/// lower-case letters (no sentence marks, numbers or abbreviations). Throws EnvironmentError naming the model when it
/// cannot be read, InputError for a count below 1.
std::vector<std::string> frequent_words(int count, const std::string& language_model = WordPriorParams{}.language_model);

/// The spelling grammar's words, one a letter: "letter_a" ... "letter_z", each pronounced as the letter's name only
/// (the dictionary's "a" is also the article's AH).
const std::vector<std::string>& letter_words();
/// Their pronunciations, (word, phones), for Recognizer::add_words: the names as the CMU dictionary has them ("B IY",
/// "D AH B AH L Y UW"), "EY" for a.
const std::vector<std::pair<std::string, std::string>>& letter_pronunciations();
/// A JSGF grammar of one spelling: 1 to `max_letters` letters.
std::string spelling_jsgf(int max_letters = 20);
/// The letters of a recognized spelling, "letter_c letter_r ..." → "cr..."; words that are no letter are skipped.
std::string spelled_word(const std::string& heard);

/// A word spelled aloud, as a person says it to the spelling grammar: "crimson" → "C, R, I, M, S, O, N" (letters
/// a-z only).
std::string spoken_letters(const std::string& word);

/// The costs of comparing a heard spelling with a word's [edits].
struct SpellingDistanceParams {
  double insertion = 1.0;
  double deletion = 1.0;
  double substitution = 1.0;
  /// A letter heard as one whose name rhymes with it (b c d e g p t v z; a j k; f s x; i y; m n; q u w).
  double near_substitution = 0.4;
  /// A letter heard that is the end of the name before it ("d e" for d: the name's "ee" heard again).
  double echo_insertion = 0.3;
};
/// The weighted edit distance between two spellings [edits].
double spelling_distance(const std::string& heard, const std::string& word, const SpellingDistanceParams& params = {});

struct SpellingMatch {
  std::string word;
  double distance = 0.0;  ///< [edits]
};
/// The word of `words` nearest the heard spelling (the first of equals); an empty word when `words` is empty.
SpellingMatch nearest_spelling(const std::string& heard, const std::vector<std::string>& words,
                               const SpellingDistanceParams& params = {});

}  // namespace ris::speech
