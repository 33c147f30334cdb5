#include "ris/speech/pronunciation.h"

#include <algorithm>
#include <array>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>
#include <unordered_map>

#include "ris/core/error.h"

namespace ris::speech {

const std::vector<std::string>& model_phones() {
  static const std::vector<std::string> p = {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D",  "DH", "EH", "ER", "EY",
                                             "F",  "G",  "HH", "IH", "IY", "JH", "K",  "L",  "M",  "N",  "NG", "OW", "OY",
                                             "P",  "R",  "S",  "SH", "T",  "TH", "UH", "UW", "V",  "W",  "Y",  "Z",  "ZH"};
  return p;
}

namespace {

constexpr std::uint8_t no_phone = 255;

std::uint8_t phone_id(const std::string& phone) {
  static const std::unordered_map<std::string, std::uint8_t> ids = [] {
    std::unordered_map<std::string, std::uint8_t> m;
    for (std::size_t i = 0; i < model_phones().size(); ++i) m[model_phones()[i]] = std::uint8_t(i);
    return m;
  }();
  const auto it = ids.find(phone);
  return it == ids.end() ? no_phone : it->second;
}

// A phone without its stress digit ("IH1" → "IH").
std::string without_stress(std::string p) {
  while (!p.empty() && p.back() >= '0' && p.back() <= '9') p.pop_back();
  return p;
}

// Near phones share a class: the vowels, a voiced / voiceless pair, the nasals, the liquids and glides.
const std::array<int, 39>& phone_classes() {
  static const std::array<int, 39> c = [] {
    std::array<int, 39> out{};
    int next = 1;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = -int(i) - 1;  // alone in its class
    auto group = [&](std::initializer_list<const char*> phones) {
      for (const char* p : phones) out[phone_id(p)] = next;
      ++next;
    };
    group({"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY", "UH", "UW"});
    group({"B", "P"});
    group({"D", "T"});
    group({"G", "K"});
    group({"V", "F"});
    group({"Z", "S"});
    group({"DH", "TH"});
    group({"ZH", "SH"});
    group({"JH", "CH"});
    group({"M", "N", "NG"});
    group({"L", "R", "W", "Y"});
    return out;
  }();
  return c;
}

std::vector<std::uint8_t> ids_of(const std::vector<std::string>& phones) {
  std::vector<std::uint8_t> ids;
  ids.reserve(phones.size());
  for (const auto& p : phones) {
    const std::uint8_t id = phone_id(p);
    if (id == no_phone) throw InputError(fmt::format("phones: '{}' is not a phone of the acoustic model", p));
    ids.push_back(id);
  }
  return ids;
}

double substitution_cost(std::uint8_t a, std::uint8_t b, const PhoneDistanceParams& p) {
  if (a == b) return 0.0;
  return phone_classes()[a] == phone_classes()[b] ? p.near_substitution : p.substitution;
}

// Edit distance of `word` against `heard`; with `anywhere`, against the stretch of `heard` it matches best (the
// heard phones before and after it are free).
double distance_ids(const std::vector<std::uint8_t>& heard, const std::vector<std::uint8_t>& word, bool anywhere,
                    const PhoneDistanceParams& p, std::vector<double>& prev, std::vector<double>& curr) {
  const std::size_t n = heard.size();
  prev.assign(n + 1, 0.0);
  curr.assign(n + 1, 0.0);
  for (std::size_t j = 0; j <= n; ++j) prev[j] = anywhere ? 0.0 : double(j) * p.insertion;
  for (std::size_t i = 1; i <= word.size(); ++i) {
    curr[0] = double(i) * p.deletion;
    for (std::size_t j = 1; j <= n; ++j)
      curr[j] = std::min({prev[j] + p.deletion, curr[j - 1] + p.insertion,
                          prev[j - 1] + substitution_cost(word[i - 1], heard[j - 1], p)});
    std::swap(prev, curr);
  }
  return anywhere ? *std::min_element(prev.begin(), prev.end()) : prev[n];
}

void check(const PhoneDistanceParams& p) {
  for (const auto& [name, c] : {std::pair{"insertion", p.insertion}, std::pair{"deletion", p.deletion},
                                std::pair{"substitution", p.substitution}, std::pair{"near_substitution", p.near_substitution}})
    if (!(c >= 0.0 && c <= 10.0)) throw InputError(fmt::format("phones: the {} cost {} must be in [0, 10]", name, c));
}

std::string phones_of(const std::vector<std::uint8_t>& ids) {
  std::string s;
  for (const auto id : ids) s += (s.empty() ? "" : " ") + model_phones()[id];
  return s;
}

}  // namespace

bool model_phone(const std::string& phone) { return phone_id(phone) != no_phone; }

std::vector<std::string> split_phones(const std::string& pronunciation) {
  std::vector<std::string> out;
  std::istringstream in(pronunciation);
  for (std::string p; in >> p;) {
    p = without_stress(p);
    if (!model_phone(p))
      throw InputError(fmt::format("phones: '{}' in '{}' is not a phone of the acoustic model", p, pronunciation));
    out.push_back(p);
  }
  return out;
}

std::string join_phones(const std::vector<std::string>& phones) {
  std::string s;
  for (const auto& p : phones) s += (s.empty() ? "" : " ") + p;
  return s;
}

double phone_distance(const std::vector<std::string>& a, const std::vector<std::string>& b, const PhoneDistanceParams& params) {
  check(params);
  std::vector<double> prev, curr;
  return distance_ids(ids_of(a), ids_of(b), false, params, prev, curr);
}

const std::string& PronouncingDictionary::cmu_path() {
  static const std::string p = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";
  return p;
}

const PronouncingDictionary& PronouncingDictionary::cmu() {
  static const PronouncingDictionary d(cmu_path());
  return d;
}

PronouncingDictionary::PronouncingDictionary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("pronouncing dictionary '{}' cannot be read", path));
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    std::string word;
    if (!(fields >> word)) continue;
    if (const auto paren = word.find('('); paren != std::string::npos) word.resize(paren);  // "a(2)"
    if (word.empty() || !std::all_of(word.begin(), word.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '\''; }))
      continue;
    Entry e{word, {}};
    for (std::string p; fields >> p;) {
      if (p[0] == '#') break;  // a comment
      const std::uint8_t id = phone_id(without_stress(p));
      if (id == no_phone)
        throw InputError(fmt::format("pronouncing dictionary '{}', line {}: '{}' is not a phone of the acoustic model", path,
                                     number, p));
      e.phones.push_back(id);
    }
    if (!e.phones.empty()) entries_.push_back(std::move(e));
  }
  if (entries_.empty()) throw InputError(fmt::format("pronouncing dictionary '{}' has no word", path));
  std::set<std::string> seen;
  for (const auto& e : entries_)
    if (seen.insert(e.word).second) words_.push_back(e.word);
}

std::vector<std::string> PronouncingDictionary::pronunciations(const std::string& word) const {
  std::vector<std::string> out;
  for (const auto& e : entries_)
    if (e.word == word) out.push_back(phones_of(e.phones));
  return out;
}

struct PronouncingDictionary::Scored {
  double key;  // the distance, or per phone
  int length;
  std::size_t entry;
};

std::vector<WordMatch> PronouncingDictionary::first_words(const std::vector<Scored>& sorted, int n, bool per_phone) const {
  std::vector<WordMatch> out;
  std::set<std::string> taken;
  for (const auto& s : sorted) {
    const Entry& e = entries_[s.entry];
    if (!taken.insert(e.word).second) continue;  // the word's nearer pronunciation came first
    out.push_back({e.word, phones_of(e.phones), per_phone ? s.key * double(e.phones.size()) : s.key});
    if (int(out.size()) == n) break;
  }
  return out;
}

std::vector<WordMatch> PronouncingDictionary::nearest(const std::vector<std::string>& heard, int n,
                                                      const PhoneDistanceParams& params) const {
  return search(heard, n, false, 1, params);
}

std::vector<WordMatch> PronouncingDictionary::within(const std::vector<std::string>& heard, int n, int min_phones,
                                                     const PhoneDistanceParams& params) const {
  return search(heard, n, true, min_phones, params);
}

std::vector<WordMatch> PronouncingDictionary::search(const std::vector<std::string>& heard, int n, bool anywhere,
                                                     int min_phones, const PhoneDistanceParams& params) const {
  check(params);
  if (n < 1) throw InputError(fmt::format("pronouncing dictionary: asked for {} words; ask for at least 1", n));
  const std::vector<std::uint8_t> h = ids_of(heard);
  std::vector<double> prev, curr;
  std::vector<Scored> scored;
  scored.reserve(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto& phones = entries_[i].phones;
    if (int(phones.size()) < min_phones) continue;
    const double d = distance_ids(h, phones, anywhere, params, prev, curr);
    // Anywhere: by edits per phone of the word, the longer first.
    scored.push_back({anywhere ? d / double(phones.size()) : d, int(phones.size()), i});
  }
  std::stable_sort(scored.begin(), scored.end(), [anywhere](const Scored& a, const Scored& b) {
    return a.key != b.key ? a.key < b.key : anywhere && a.length > b.length;
  });
  return first_words(scored, n, anywhere);
}

}  // namespace ris::speech
