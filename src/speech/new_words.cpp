#include "ris/speech/new_words.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <deque>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <pocketsphinx.h>
#include <set>
#include <sphinxbase/err.h>
#include <sphinxbase/ngram_model.h>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "ris/core/error.h"
#include "ris/speech/grammar.h"

namespace ris::speech {

std::string to_string(Domain d) {
  switch (d) {
    case Domain::colour: return "colour";
    case Domain::shape: return "shape";
    case Domain::size: return "size";
    case Domain::material: return "material";
  }
  return "?";
}

namespace {

// One synset of a WordNet data file (wndb(5WN)): "offset lex_filenum ss_type w_cnt word lex_id ... p_cnt
// pointer_symbol offset pos source/target ... | gloss".
struct Synset {
  int lex_file = 0;
  char type = 'n';  // n, a (head adjective), s (satellite)
  std::vector<std::string> words;
  struct Pointer {
    std::string symbol;
    long offset = 0;
    char pos = 'n';
  };
  std::vector<Pointer> pointers;
  std::string gloss;
};
using Synsets = std::unordered_map<long, Synset>;

Synsets read_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw EnvironmentError(fmt::format("wordnet: cannot read '{}' (install wordnet-base)", path));
  Synsets out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == ' ') continue;  // the licence header
    const auto bar = line.find(" | ");
    std::istringstream f(line.substr(0, bar));
    long offset = 0;
    std::string type, count;
    Synset s;
    if (!(f >> offset >> s.lex_file >> type >> count) || type.empty())
      throw InputError(fmt::format("wordnet: line {} of '{}' is not a synset", number, path));
    s.type = type[0];
    int words = 0;
    if (const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), words, 16);
        ec != std::errc{} || end != count.data() + count.size() || words < 1)
      throw InputError(fmt::format("wordnet: line {} of '{}' has the word count '{}', not a hexadecimal number", number, path, count));
    for (int i = 0; i < words; ++i) {
      std::string word, lex_id;
      if (!(f >> word >> lex_id)) throw InputError(fmt::format("wordnet: line {} of '{}' ends in its words", number, path));
      if (const auto paren = word.find('('); paren != std::string::npos) word.resize(paren);  // "big(p)"
      std::transform(word.begin(), word.end(), word.begin(), [](unsigned char c) { return char(std::tolower(c)); });
      s.words.push_back(word);
    }
    int pointers = 0;
    if (!(f >> pointers)) throw InputError(fmt::format("wordnet: line {} of '{}' has no pointer count", number, path));
    for (int i = 0; i < pointers; ++i) {
      Synset::Pointer p;
      std::string pos, source_target;
      if (!(f >> p.symbol >> p.offset >> pos >> source_target) || pos.empty())
        throw InputError(fmt::format("wordnet: line {} of '{}' ends in its pointers", number, path));
      p.pos = pos[0] == 's' ? 'a' : pos[0];
      s.pointers.push_back(std::move(p));
    }
    if (bar != std::string::npos) s.gloss = line.substr(bar + 3);
    out.emplace(offset, std::move(s));
  }
  return out;
}

// The synsets holding `word` (of `type`, or any when 0).
std::vector<long> synsets_of(const Synsets& s, const std::string& word, char type = 0) {
  std::vector<long> out;
  for (const auto& [offset, synset] : s)
    if ((type == 0 || synset.type == type) && std::find(synset.words.begin(), synset.words.end(), word) != synset.words.end())
      out.push_back(offset);
  std::sort(out.begin(), out.end());
  return out;
}

// `roots` and every noun below them by hyponymy (instances included), to `depth` levels: breadth first, so that a
// synset with several hypernyms is taken at its shallowest.
std::set<long> hyponyms(const Synsets& nouns, const std::vector<long>& roots, int depth = std::numeric_limits<int>::max()) {
  std::set<long> out;
  std::deque<std::pair<long, int>> todo;
  for (long r : roots) todo.emplace_back(r, 0);
  while (!todo.empty()) {
    const auto [offset, d] = todo.front();
    todo.pop_front();
    if (!out.insert(offset).second) continue;
    const auto it = nouns.find(offset);
    if (it == nouns.end() || d >= depth) continue;
    for (const auto& p : it->second.pointers)
      if ((p.symbol == "~" || p.symbol == "~i") && p.pos == 'n') todo.emplace_back(p.offset, d + 1);
  }
  return out;
}

// The adjectives derived from, pertaining to or being an attribute of one of `nouns`.
std::set<long> adjectives_of(const Synsets& adjectives, const std::set<long>& nouns) {
  std::set<long> out;
  for (const auto& [offset, s] : adjectives)
    for (const auto& p : s.pointers)
      if ((p.symbol == "+" || p.symbol == "\\" || p.symbol == "=") && p.pos == 'n' && nouns.count(p.offset)) out.insert(offset);
  return out;
}

// `heads` and the satellites similar to them.
std::set<long> clusters(const Synsets& adjectives, const std::vector<long>& heads) {
  std::set<long> out(heads.begin(), heads.end());
  for (const auto& [offset, s] : adjectives)
    for (const auto& p : s.pointers)
      if (p.symbol == "&" && std::binary_search(heads.begin(), heads.end(), p.offset)) out.insert(offset);
  return out;
}

std::vector<long> joined(std::vector<long> a, const std::vector<long>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  return a;
}

}  // namespace

DomainLexicon::DomainLexicon(const std::string& dir) {
  const Synsets nouns = read_data(dir + "/data.noun");
  const Synsets adjectives = read_data(dir + "/data.adj");
  for (const auto& [offset, s] : adjectives)
    for (const auto& w : s.words)
      if (speakable(w)) adjectives_.insert(w);
  auto add = [&](const Synsets& s, const std::set<long>& synsets, Domain d) {
    for (long offset : synsets) {
      const auto it = s.find(offset);
      if (it == s.end()) continue;
      for (const auto& w : it->second.words) {
        if (!speakable(w)) continue;
        auto& ds = domains_[w];
        if (std::find(ds.begin(), ds.end(), d) == ds.end()) ds.push_back(d);
      }
    }
  };
  // Colours: "color, colour, coloring, colouring: a visual attribute of things ..." (noun.attribute).
  std::vector<long> colour;
  for (long o : synsets_of(nouns, "coloring"))
    if (nouns.at(o).lex_file == 7) colour.push_back(o);
  const auto colours = hyponyms(nouns, colour);
  add(nouns, colours, Domain::colour);
  add(adjectives, adjectives_of(adjectives, colours), Domain::colour);
  add(adjectives, clusters(adjectives, joined(synsets_of(adjectives, "chromatic", 'a'), synsets_of(adjectives, "achromatic", 'a'))),
      Domain::colour);
  // Shapes: the lexicographer file noun.shape (25).
  std::set<long> shapes;
  for (const auto& [offset, s] : nouns)
    if (s.lex_file == 25) shapes.insert(offset);
  add(nouns, shapes, Domain::shape);
  add(adjectives, adjectives_of(adjectives, shapes), Domain::shape);
  // Sizes: the head adjectives whose attribute is "size", and their satellites.
  std::set<long> size_nouns;
  for (long o : synsets_of(nouns, "size")) size_nouns.insert(o);
  std::vector<long> size_heads;
  for (const auto& [offset, s] : adjectives)
    if (s.type == 'a')
      for (const auto& p : s.pointers)
        if (p.symbol == "=" && size_nouns.count(p.offset)) size_heads.push_back(offset);
  std::sort(size_heads.begin(), size_heads.end());
  add(adjectives, clusters(adjectives, size_heads), Domain::size);
  // Materials: noun.substance (27) under material, alloy, metallic element and solid; fabrics (noun.artifact).
  std::vector<long> material_roots, solids;
  for (const char* w : {"material", "alloy", "metallic_element", "fabric"})
    for (long o : synsets_of(nouns, w))
      if (nouns.at(o).lex_file == 27 || (std::string(w) == "fabric" && nouns.at(o).lex_file == 6)) material_roots.push_back(o);
  for (long o : synsets_of(nouns, "solid"))
    if (nouns.at(o).lex_file == 27) solids.push_back(o);
  auto materials = hyponyms(nouns, material_roots);
  const auto solid = hyponyms(nouns, solids, 2);
  materials.insert(solid.begin(), solid.end());
  add(nouns, materials, Domain::material);
  auto material_adjectives = adjectives_of(adjectives, materials);
  const auto made_of = clusters(adjectives, joined(synsets_of(adjectives, "metallic", 'a'), synsets_of(adjectives, "woody", 'a')));
  material_adjectives.insert(made_of.begin(), made_of.end());
  for (const auto& [offset, s] : adjectives)
    if (s.lex_file == 1 && (s.gloss.find("made of") != std::string::npos || s.gloss.find("made from") != std::string::npos ||
                            s.gloss.find("consisting of") != std::string::npos))
      material_adjectives.insert(offset);
  add(adjectives, material_adjectives, Domain::material);
  // The names of the domains are none of their properties ("a color one", "a material one").
  auto drop = [&](const Synsets& s, const std::vector<long>& roots) {
    for (long o : roots)
      if (const auto it = s.find(o); it != s.end())
        for (const auto& w : it->second.words) domains_.erase(w);
  };
  std::vector<long> material;
  for (long o : synsets_of(nouns, "stuff"))
    if (nouns.at(o).lex_file == 27) material.push_back(o);
  drop(nouns, colour);
  drop(nouns, material);
  drop(nouns, solids);
  if (domains_.empty()) throw InputError(fmt::format("wordnet: '{}' holds no colour, shape, size or material", dir));
  for (const auto& [w, d] : domains_) words_.push_back(w);
}

const std::string& DomainLexicon::default_dir() {
  static const std::string d = "/usr/share/wordnet";
  return d;
}

const DomainLexicon& DomainLexicon::wordnet() {
  static const DomainLexicon l;
  return l;
}

std::vector<Domain> DomainLexicon::domains(const std::string& word) const {
  const auto it = domains_.find(word);
  return it == domains_.end() ? std::vector<Domain>{} : it->second;
}

namespace {

// A language model read quietly, freed with its log table.
struct LanguageModel {
  logmath_t* lmath = nullptr;
  ngram_model_t* lm = nullptr;
  LanguageModel(const std::string& path, const char* who) : lmath(logmath_init(1.0001, 0, 0)) {
    FILE* log = err_get_logfp();
    err_set_logfp(nullptr);  // the reader's progress lines, and its complaint of a missing file (ours names it)
    lm = ngram_model_read(nullptr, path.c_str(), NGRAM_AUTO, lmath);
    err_set_logfp(log);
    if (!lm) {
      logmath_free(lmath);
      throw EnvironmentError(fmt::format("{}: cannot read the language model '{}'", who, path));
    }
  }
  ~LanguageModel() {
    ngram_model_free(lm);
    logmath_free(lmath);
  }
  LanguageModel(const LanguageModel&) = delete;
  LanguageModel& operator=(const LanguageModel&) = delete;
};

}  // namespace

std::vector<std::string> frequent_words(int count, const std::string& language_model) {
  if (count < 1) throw InputError(fmt::format("frequent words: count = {} must be at least 1", count));
  const LanguageModel m(language_model, "frequent words");
  const int32 n = int32(ngram_model_get_counts(m.lm)[0]);
  std::vector<std::pair<int32, std::string>> scored;
  for (int32 wid = 0; wid < n; ++wid) {
    const char* w = ngram_word(m.lm, wid);
    if (!w || !*w || !std::all_of(w, w + std::strlen(w), [](char c) { return c >= 'a' && c <= 'z'; })) continue;
    int32 used = 0;
    scored.emplace_back(ngram_ng_prob(m.lm, wid, nullptr, 0, &used), w);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (scored.size() > std::size_t(count)) scored.resize(std::size_t(count));
  std::vector<std::string> out;
  for (auto& [score, w] : scored) out.push_back(std::move(w));
  return out;
}

std::map<std::string, double> word_priors(const std::vector<std::string>& words, const WordPriorParams& params) {
  if (!(params.exponent >= 0.0 && params.exponent <= 1.0))
    throw InputError(fmt::format("word priors: exponent = {} must be in [0, 1]", params.exponent));
  if (words.empty()) throw InputError("word priors: no words to weigh");
  const LanguageModel m(params.language_model, "word priors");
  logmath_t* lmath = m.lmath;
  ngram_model_t* lm = m.lm;
  // The unigrams [ln], the model's smallest for a word it lacks.
  const int32 unknown = ngram_unknown_wid(lm);
  std::vector<double> ln(words.size(), std::numeric_limits<double>::quiet_NaN());
  double smallest = 0.0;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const int32 id = ngram_wid(lm, words[i].c_str());
    if (id == unknown || id < 0) continue;
    ln[i] = logmath_log_to_ln(lmath, ngram_probv(lm, words[i].c_str(), nullptr));
    smallest = std::min(smallest, ln[i]);
  }
  double mass = 0.0;
  for (auto& l : ln) {
    if (std::isnan(l)) l = smallest;
    mass += std::exp(l);
  }
  std::map<std::string, double> out;
  for (std::size_t i = 0; i < words.size(); ++i) out[words[i]] = std::exp(params.exponent * (ln[i] - std::log(mass)));
  return out;
}

const std::vector<std::pair<std::string, std::string>>& letter_pronunciations() {
  static const std::vector<std::pair<std::string, std::string>> l = [] {
    const char* names[26] = {"EY",      "B IY",   "S IY",  "D IY", "IY",     "EH F",  "JH IY",  "EY CH",   "AY",
                             "JH EY",   "K EY",   "EH L",  "EH M", "EH N",   "OW",    "P IY",   "K Y UW",  "AA R",
                             "EH S",    "T IY",   "Y UW",  "V IY", "D AH B AH L Y UW", "EH K S", "W AY",  "Z IY"};
    std::vector<std::pair<std::string, std::string>> out;
    for (int i = 0; i < 26; ++i) out.emplace_back("letter_" + std::string(1, char('a' + i)), names[i]);
    return out;
  }();
  return l;
}

const std::vector<std::string>& letter_words() {
  static const std::vector<std::string> l = [] {
    std::vector<std::string> out;
    for (const auto& [w, phones] : letter_pronunciations()) out.push_back(w);
    return out;
  }();
  return l;
}

std::string spelling_jsgf(int max_letters) {
  if (max_letters < 1 || max_letters > 40)
    throw InputError(fmt::format("spelling grammar: max_letters = {} must be in 1..40", max_letters));
  std::string letters;
  for (const auto& l : letter_words()) letters += (letters.empty() ? "" : " | ") + l;
  std::string spelling = "<letter>";
  for (int i = 1; i < max_letters; ++i) spelling += " [<letter>";
  spelling += std::string(std::size_t(max_letters - 1), ']');
  return fmt::format("#JSGF V1.0;\ngrammar spelling;\npublic <spelling> = {};\n<letter> = {};\n", spelling, letters);
}

std::string spelled_word(const std::string& heard) {
  std::string out;
  std::istringstream in(heard);
  for (std::string w; in >> w;)
    if (w.size() == 8 && w.rfind("letter_", 0) == 0 && w[7] >= 'a' && w[7] <= 'z') out += w[7];
  return out;
}

std::string spoken_letters(const std::string& word) {
  std::string out;
  for (char c : word)
    if (c >= 'a' && c <= 'z') out += (out.empty() ? "" : ", ") + std::string(1, char(c - 'a' + 'A'));
  return out;
}

namespace {

// Letters whose names rhyme share a class.
int letter_class(char c) {
  static const std::array<int, 26> classes = [] {
    std::array<int, 26> out{};
    for (int i = 0; i < 26; ++i) out[std::size_t(i)] = -i - 1;
    int next = 1;
    for (const char* group : {"bcdegptvz", "ajk", "fsx", "iy", "mn", "quw"}) {
      for (const char* g = group; *g; ++g) out[std::size_t(*g - 'a')] = next;
      ++next;
    }
    return out;
  }();
  return c >= 'a' && c <= 'z' ? classes[std::size_t(c - 'a')] : 1000 + c;
}

}  // namespace

double spelling_distance(const std::string& heard, const std::string& word, const SpellingDistanceParams& p) {
  std::vector<double> prev(word.size() + 1), curr(word.size() + 1);
  for (std::size_t j = 0; j <= word.size(); ++j) prev[j] = double(j) * p.deletion;
  for (std::size_t i = 1; i <= heard.size(); ++i) {
    // An "e" after a letter whose name ends in its sound (b c d g p t v z), an "a" after j or k: an echo.
    const char a = heard[i - 1];
    const bool echo = i >= 2 && ((a == 'e' && std::string("bcdgptvz").find(heard[i - 2]) != std::string::npos) ||
                                 (a == 'a' && (heard[i - 2] == 'j' || heard[i - 2] == 'k')));
    const double insertion = echo ? p.echo_insertion : p.insertion;
    curr[0] = prev[0] + insertion;
    for (std::size_t j = 1; j <= word.size(); ++j) {
      const char b = word[j - 1];
      const double sub = a == b ? 0.0 : letter_class(a) == letter_class(b) ? p.near_substitution : p.substitution;
      curr[j] = std::min({prev[j] + insertion, curr[j - 1] + p.deletion, prev[j - 1] + sub});
    }
    std::swap(prev, curr);
  }
  return prev[word.size()];
}

SpellingMatch nearest_spelling(const std::string& heard, const std::vector<std::string>& words, const SpellingDistanceParams& params) {
  SpellingMatch best{"", std::numeric_limits<double>::infinity()};
  for (const auto& w : words) {
    // The distance is at least the difference in length times the cheaper of insertion and deletion.
    const double bound = double(heard.size() > w.size() ? heard.size() - w.size() : w.size() - heard.size()) *
                         std::min({params.insertion, params.deletion, params.echo_insertion});
    if (bound >= best.distance) continue;
    const double d = spelling_distance(heard, w, params);
    if (d < best.distance) best = {w, d};
  }
  if (best.word.empty()) best.distance = 0.0;
  return best;
}

}  // namespace ris::speech
