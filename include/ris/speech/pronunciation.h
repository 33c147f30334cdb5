// Words by their sound, for teaching a word the grammar lacks (issue 17): the phones the recognizer's phone loop
// heard over the unknown stretch, and the CMU pronouncing dictionary that pocketsphinx-en-us ships searched for
// the pronunciations nearest them by a weighted phone edit distance, for the recognizer to rescore on the audio
// itself.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ris::speech {

/// The acoustic model's 39 phones (ARPAbet, upper case, without stress): AA AE AH ... Z ZH.
const std::vector<std::string>& model_phones();
/// Whether `phone` is one of them.
bool model_phone(const std::string& phone);
/// "K R IH1 M Z AH0 N" → {"K", "R", "IH", "M", "Z", "AH", "N"} (stress digits dropped). Throws InputError naming a
/// phone the model lacks.
std::vector<std::string> split_phones(const std::string& pronunciation);
/// {"K", "R"} → "K R".
std::string join_phones(const std::vector<std::string>& phones);

/// The costs of the phone edit distance [edits].
struct PhoneDistanceParams {
  double insertion = 1.0;             ///< A phone heard that the word lacks.
  double deletion = 1.0;              ///< A phone of the word not heard.
  double substitution = 1.0;          ///< One phone heard as another.
  /// One phone heard as a near one: two vowels, a voiced consonant and its voiceless twin (B P, D T, G K, V F,
  /// Z S, DH TH, ZH SH, JH CH), two nasals (M N NG), or L R W Y.
  double near_substitution = 0.5;
};

/// The weighted edit distance between two phone strings [edits]. Throws InputError for a phone the model lacks.
double phone_distance(const std::vector<std::string>& a, const std::vector<std::string>& b, const PhoneDistanceParams& params = {});

struct WordMatch {
  std::string word;
  std::string phones;     ///< Its pronunciation that matched.
  double distance = 0.0;  ///< [edits]
};

/// A pronouncing dictionary in the CMU format ("word PH ON ES", variants "word(2) ..."), words a-z and
/// apostrophes only (the grammar's): others are skipped.
class PronouncingDictionary {
 public:
  /// Throws InputError naming the file when it cannot be read, or the line of a phone the model lacks.
  explicit PronouncingDictionary(const std::string& path = cmu_path());
  /// The dictionary pocketsphinx-en-us ships.
  static const std::string& cmu_path();
  /// The CMU dictionary, read once per process (134k words: about half a second).
  static const PronouncingDictionary& cmu();

  /// Pronunciations held (a word may have several).
  std::size_t size() const { return entries_.size(); }
  /// Every word held, each once, in the file's order.
  const std::vector<std::string>& words() const { return words_; }
  /// Every pronunciation of `word` ("K R IH M Z AH N"), none when it has none.
  std::vector<std::string> pronunciations(const std::string& word) const;
  /// The `n` words whose pronunciation is nearest `heard` (each word once, by its nearest variant), nearest first;
  /// a tie goes to the word first in the dictionary.
  std::vector<WordMatch> nearest(const std::vector<std::string>& heard, int n, const PhoneDistanceParams& params = {}) const;
  /// The `n` words of at least `min_phones` phones whose pronunciation best matches some stretch of `heard`, by
  /// edits per phone of the word, then the longer first: the candidates when `heard` may hold several words.
  std::vector<WordMatch> within(const std::vector<std::string>& heard, int n, int min_phones = 2,
                                const PhoneDistanceParams& params = {}) const;

 private:
  struct Entry {
    std::string word;
    std::vector<std::uint8_t> phones;
  };
  struct Scored;
  std::vector<WordMatch> search(const std::vector<std::string>& heard, int n, bool anywhere, int min_phones,
                                const PhoneDistanceParams& params) const;
  // The first `n` distinct words of `sorted`, with their distances (per phone in `sorted` when `per_phone`).
  std::vector<WordMatch> first_words(const std::vector<Scored>& sorted, int n, bool per_phone) const;
  std::vector<Entry> entries_;  // in the file's order
  std::vector<std::string> words_;
};

}  // namespace ris::speech
