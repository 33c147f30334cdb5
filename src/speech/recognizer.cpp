#include "ris/speech/recognizer.h"

#include "ris/speech/adaptation.h"

#include <pocketsphinx.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/fsg_model.h>
#include <sphinxbase/jsgf.h>
#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <sstream>

#include "ris/core/error.h"
#include "ris/speech/grammar.h"
#include "ris/speech/pronunciation.h"
#include "ris/speech/synthesizer.h"

namespace ris::speech {

std::string to_string(RecognitionStatus s) {
  switch (s) {
    case RecognitionStatus::recognized: return "recognized";
    case RecognitionStatus::rejected_audio: return "rejected_audio";
    case RecognitionStatus::no_match: return "no_match";
    case RecognitionStatus::out_of_grammar: return "out_of_grammar";
    case RecognitionStatus::unsure: return "unsure";
  }
  return "?";
}

struct Recognizer::Impl {
  RecognizerParams params;
  cmd_ln_t* config = nullptr;
  ps_decoder_t* ps = nullptr;
  bool has_grammar = false;
  bool has_garbage_words = false;
  std::string last_text;  // the last utterance recognized (for next_best), empty when there is none
  std::vector<std::unique_ptr<Recognizer>> checks;  // the other front ends (cross_check), same words and grammar
  bool own_dither = false;  // ris dithers the samples, not PocketSphinx (a cross-check's decoder)
  ~Impl() {
    if (ps) ps_free(ps);
    if (config) cmd_ln_free_r(config);
  }
};

void RecognizerParams::validate() const {
  if (!(language_weight > 0.0 && language_weight <= 50.0))
    throw InputError(fmt::format("speech: language_weight = {} must be in (0, 50]", language_weight));
  for (const auto& [name, value] : {std::pair{"word_insertion_penalty", word_insertion_penalty},
                                    std::pair{"silence_probability", silence_probability},
                                    std::pair{"filler_probability", filler_probability}})
    if (!(value > 0.0 && value <= 1.0)) throw InputError(fmt::format("speech: {} = {} must be a probability in (0, 1]", name, value));
  if (!(background_db >= 0.0 && background_db <= 60.0))
    throw InputError(fmt::format("speech: background_db = {} must be in [0, 60] dB (0: off)", background_db));
  if (!(background_min_seconds >= 0.0 && background_min_seconds <= 2.0))
    throw InputError(fmt::format("speech: background_min_seconds = {} must be in [0, 2] s", background_min_seconds));
  if (!(garbage_probability >= 0.0 && garbage_probability <= 1.0))
    throw InputError(fmt::format("speech: garbage_probability = {} must be in [0, 1] (0: no garbage model)", garbage_probability));
  denoise.validate();
  if (!(vtln_warp >= 0.8 && vtln_warp <= 1.25)) throw InputError(fmt::format("speech: vtln_warp = {} must be in [0.8, 1.25]", vtln_warp));
  if (!(beam > 0.0 && beam < 1.0)) throw InputError(fmt::format("speech: beam = {:g} must be in (0, 1)", beam));
  if (!(word_beam > 0.0 && word_beam < 1.0)) throw InputError(fmt::format("speech: word_beam = {:g} must be in (0, 1)", word_beam));
  if (max_hmms_per_frame != -1 && max_hmms_per_frame < 100)
    throw InputError(fmt::format("speech: max_hmms_per_frame = {} must be -1 (no limit) or at least 100", max_hmms_per_frame));
  if (top_n < 1 || top_n > 16) throw InputError(fmt::format("speech: top_n = {} must be in 1..16", top_n));
}

Recognizer::Recognizer(RecognizerParams params) : Recognizer(std::move(params), false) {}

Recognizer::Recognizer(RecognizerParams params, bool own_dither) : impl_(std::make_unique<Impl>()) {
  impl_->params = std::move(params);
  impl_->own_dither = own_dither;
  const auto& p = impl_->params;
  p.validate();
  if (!std::filesystem::is_directory(p.model_dir))
    throw EnvironmentError(fmt::format("speech: the acoustic model '{}' does not exist{}", p.model_dir,
                                       p.model_dir == RecognizerParams{}.model_dir ? " (install pocketsphinx-en-us)" : ""));
  if (!std::filesystem::is_regular_file(p.dictionary))
    throw EnvironmentError(fmt::format("speech: the dictionary '{}' does not exist (install pocketsphinx-en-us)", p.dictionary));
  // The dither is random noise added to the samples: seeded, so the same audio is always heard the same way.
  const std::string seed = std::to_string(p.dither_seed);
  const std::string lw = fmt::format("{}", p.language_weight), wip = fmt::format("{}", p.word_insertion_penalty),
                    silprob = fmt::format("{}", p.silence_probability), fillprob = fmt::format("{}", p.filler_probability);
  const std::string beam = fmt::format("{:g}", p.beam), wbeam = fmt::format("{:g}", p.word_beam),
                    maxhmmpf = fmt::format("{}", p.max_hmms_per_frame), topn = fmt::format("{}", p.top_n);
  impl_->config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", p.model_dir.c_str(), "-dict", p.dictionary.c_str(),
                              "-logfn", "/dev/null", "-dither", own_dither ? "no" : "yes", "-seed", seed.c_str(), "-cmn", "current", "-lw",
                              lw.c_str(), "-wip", wip.c_str(), "-silprob", silprob.c_str(), "-fillprob", fillprob.c_str(),
                              "-remove_noise", p.remove_noise ? "yes" : "no", "-beam", beam.c_str(), "-wbeam",
                              wbeam.c_str(), "-maxhmmpf", maxhmmpf.c_str(), "-topn", topn.c_str(), nullptr);
  if (impl_->config && p.vtln_warp != 1.0) {
    cmd_ln_set_str_r(impl_->config, "-warp_type", "inverse_linear");
    cmd_ln_set_str_r(impl_->config, "-warp_params", fmt::format("{}", p.vtln_warp).c_str());
  }
  // An explicit transform, or the one an MLLR enrollment left in the model's folder.
  const std::string mllr = !p.mllr.empty() ? p.mllr : model_mllr(p.model_dir).string();
  if (impl_->config && !mllr.empty()) {
    if (!std::filesystem::is_regular_file(mllr))
      throw InputError(fmt::format("speech: the MLLR transform '{}' does not exist", mllr));
    cmd_ln_set_str_r(impl_->config, "-mllr", mllr.c_str());
  }
  if (!impl_->config) throw EnvironmentError("speech: PocketSphinx refused its configuration");
  impl_->ps = ps_init(impl_->config);
  if (!impl_->ps) throw EnvironmentError(fmt::format("speech: PocketSphinx could not load '{}'", p.model_dir));
  if (p.cross_check) {
    RecognizerParams enhanced = p, raw = p;
    enhanced.cross_check = raw.cross_check = false;
    enhanced.denoise.enabled = !p.denoise.enabled;
    raw.remove_noise = !p.remove_noise;
    impl_->checks.push_back(std::unique_ptr<Recognizer>(new Recognizer(enhanced, true)));
    impl_->checks.push_back(std::unique_ptr<Recognizer>(new Recognizer(raw, true)));
  }
}

Recognizer::~Recognizer() = default;

bool Recognizer::has_word(const std::string& word) const { return pronunciation(word).has_value(); }

std::optional<std::string> Recognizer::pronunciation(const std::string& word) const {
  // The pronunciation is a copy the caller frees.
  char* phones = ps_lookup_word(impl_->ps, word.c_str());
  if (!phones) return std::nullopt;
  std::string out(phones);
  ckd_free(phones);
  return out;
}

void Recognizer::add_words(const std::vector<std::pair<std::string, std::string>>& words) {
  // Every pronunciation checked first, so that a refused one adds none.
  for (const auto& [word, phones] : words) {
    std::istringstream in(phones);
    bool any = false;
    for (std::string p; in >> p; any = true)
      if (!model_phone(p))
        throw InputError(fmt::format("speech: the pronunciation '{}' of '{}' has '{}', which is no phone of the model",
                                     phones, word, p));
    if (!any || word.empty()) throw InputError(fmt::format("speech: the pronunciation '{}' of '{}' is empty", phones, word));
  }
  impl_->last_text.clear();  // the lattice is gone with the search
  for (auto& check : impl_->checks) check->add_words(words);
  add_own_words(words);
}

void Recognizer::add_own_words(const std::vector<std::pair<std::string, std::string>>& words) {
  for (std::size_t i = 0; i < words.size(); ++i) {
    const auto& [word, phones] = words[i];
    // The search is rebuilt after the last word only.
    if (ps_add_word(impl_->ps, word.c_str(), phones.c_str(), i + 1 == words.size()) < 0)
      throw InputError(fmt::format("speech: PocketSphinx refused the pronunciation '{}' of '{}'", phones, word));
  }
}

void Recognizer::add_word(const std::string& word, const std::string& phones) { add_words({{word, phones}}); }

namespace {

std::string garbage_word_of(const std::string& phone) {
  std::string w = "garbage_" + phone;
  for (auto& c : w) c = char(std::tolower(static_cast<unsigned char>(c)));
  return w;
}

// The name of the grammar's first public rule ("public <command> = ..."), or empty.
std::string public_rule_of(const std::string& jsgf) {
  const std::size_t at = jsgf.find("public <");
  if (at == std::string::npos) return {};
  const std::size_t from = at + 8, to = jsgf.find('>', from);
  return to == std::string::npos ? std::string{} : jsgf.substr(from, to - from);
}

}  // namespace

bool Recognizer::garbage_word(const std::string& word) { return word.rfind("garbage_", 0) == 0; }

namespace {

// Whether a sentence heard went through the garbage model.
bool through_garbage(const std::string& sentence) {
  std::istringstream words(sentence);
  for (std::string w; words >> w;)
    if (Recognizer::garbage_word(w)) return true;
  return false;
}

}  // namespace

void Recognizer::set_grammar(const std::string& jsgf_in, const std::vector<std::string>& words,
                             const std::map<std::string, double>& word_probability_in) {
  impl_->last_text.clear();  // the lattice is gone with the search
  for (auto& check : impl_->checks) check->set_grammar(jsgf_in, words, word_probability_in);
  // The garbage model: a rule of one or more of any phone, beside the grammar's public rule.
  std::string jsgf = jsgf_in;
  std::map<std::string, double> word_probability = word_probability_in;
  std::string top;
  if (impl_->params.garbage_probability > 0.0) {
    top = public_rule_of(jsgf);
    if (top.empty()) throw InputError("speech: the grammar has no public rule");
    if (!impl_->has_garbage_words) {
      std::vector<std::pair<std::string, std::string>> phone_words;
      for (const auto& p : model_phones()) phone_words.emplace_back(garbage_word_of(p), p);
      add_own_words(phone_words);  // the other front ends add their own in their set_grammar
      impl_->has_garbage_words = true;
    }
    std::string phones;
    for (const auto& p : model_phones()) {
      phones += (phones.empty() ? "" : " | ") + garbage_word_of(p);
      word_probability[garbage_word_of(p)] = impl_->params.garbage_probability;
    }
    jsgf += fmt::format(
        "public <ris_heard> = <{}> | <ris_garbage>;\n<ris_garbage> = <ris_phone>+;\n<ris_phone> = {};\n", top, phones);
  }
  for (const auto& [word, p] : word_probability)
    if (!(p > 0.0 && p <= 1.0)) throw InputError(fmt::format("speech: the probability {} of '{}' must be in (0, 1]", p, word));
  std::vector<std::string> missing;
  for (const auto& w : words)
    if (!has_word(w)) missing.push_back(w);
  if (!missing.empty())
    throw InputError(fmt::format("speech: no pronunciation for {}; add one (Recognizer::add_word or pronounce)",
                                 fmt::join(missing, ", ")));
  // What ps_set_jsgf_string does, but freeing the parsed grammar, which PocketSphinx 0.8 leaks on every call.
  std::unique_ptr<jsgf_t, void (*)(jsgf_t*)> grammar(jsgf_parse_string(jsgf.c_str(), nullptr), jsgf_grammar_free);
  if (!grammar) throw InputError("speech: PocketSphinx rejected the grammar");
  // The rule decoded by: the garbage's beside the grammar's, else the grammar's first public rule (by name: PocketSphinx's
  // own choice among several public rules is its hash table's order).
  const std::string wanted = "." + (top.empty() ? public_rule_of(jsgf) : std::string("ris_heard")) + ">";
  jsgf_rule_t* rule = nullptr;
  for (jsgf_rule_iter_t* it = jsgf_rule_iter(grammar.get()); it; it = jsgf_rule_iter_next(it)) {
    const std::string name = jsgf_rule_name(jsgf_rule_iter_rule(it));  // "<grammar.rule>"
    if (wanted.size() > 2 && name.size() > wanted.size() && name.compare(name.size() - wanted.size(), wanted.size(), wanted) == 0) {
      rule = jsgf_rule_iter_rule(it);
      jsgf_rule_iter_free(it);
      break;
    }
  }
  if (!rule) throw InputError("speech: the grammar has no public rule");
  fsg_model_t* fsg = jsgf_build_fsg(grammar.get(), rule, ps_get_logmath(impl_->ps),
                                    cmd_ln_float32_r(impl_->config, "-lw"));
  if (!fsg) throw InputError("speech: PocketSphinx cannot build the grammar's state graph");
  if (!word_probability.empty()) {
    // A weight on a JSGF word is not scaled by the language weight (and one on a rule is dropped): the words'
    // costs go on the state graph's transitions instead, as log(p) * lw like the grammar's own.
    logmath_t* lmath = ps_get_logmath(impl_->ps);
    const double lw = cmd_ln_float32_r(impl_->config, "-lw");
    std::vector<int32> cost(std::size_t(fsg_model_n_word(fsg)), 0);
    for (int32 wid = 0; wid < fsg_model_n_word(fsg); ++wid)
      if (const auto it = word_probability.find(fsg_model_word_str(fsg, wid)); it != word_probability.end())
        cost[std::size_t(wid)] = int32(std::lround(logmath_log(lmath, it->second) * lw));
    for (int32 state = 0; state < fsg_model_n_state(fsg); ++state)
      for (fsg_arciter_t* arc = fsg_model_arcs(fsg, state); arc; arc = fsg_arciter_next(arc)) {
        fsg_link_t* link = fsg_arciter_get(arc);
        if (link->wid >= 0) link->logs2prob += cost[std::size_t(link->wid)];
      }
  }
  const int set = ps_set_fsg(impl_->ps, "ris", fsg);
  fsg_model_free(fsg);  // the decoder keeps its own reference
  if (set != 0) throw InputError("speech: PocketSphinx rejected the grammar");
  if (ps_set_search(impl_->ps, "ris") != 0) throw InputError("speech: PocketSphinx cannot use the grammar");
  impl_->has_grammar = true;
}

namespace {
// espeak-ng's ASCII phoneme names (as espeak_TextToPhonemes gives them for English) → CMU ARPAbet.
const std::map<std::string, std::string>& espeak_to_arpabet() {
  static const std::map<std::string, std::string> m = {
      {"p", "P"},   {"b", "B"},   {"t", "T"},   {"d", "D"},   {"k", "K"},   {"g", "G"},   {"f", "F"},   {"v", "V"},
      {"T", "TH"},  {"D", "DH"},  {"s", "S"},   {"z", "Z"},   {"S", "SH"},  {"Z", "ZH"},  {"h", "HH"},  {"m", "M"},
      {"n", "N"},   {"N", "NG"},  {"l", "L"},   {"r", "R"},   {"w", "W"},   {"j", "Y"},   {"tS", "CH"}, {"dZ", "JH"},
      {"i:", "IY"}, {"i", "IY"}, {"I", "IH"},  {"E", "EH"},  {"a", "AE"},  {"A:", "AA"}, {"A@", "AA R"}, {"0", "AA"},
      {"O:", "AO"}, {"O@", "AO R"}, {"U", "UH"}, {"u:", "UW"}, {"V", "AH"}, {"@", "AH"}, {"3:", "ER"}, {"3", "ER"},
      {"eI", "EY"}, {"aI", "AY"}, {"OI", "OY"}, {"oU", "OW"}, {"aU", "AW"}, {"I@", "IH R"}, {"e@", "EH R"},
      {"U@", "UH R"}, {"@L", "AH L"}, {"@r", "ER"}, {"aI@", "AY ER"}, {"aU@", "AW ER"}, {"t#", "T"}, {"n-", "N"},
      {"l-", "L"}, {"r-", "R"}, {"i@", "IY AH"}, {"IR", "IH R"}, {"VR", "AH R"}, {"ER", "EH R"}, {"I2", "IH"},
      {"I#", "IH"}, {"@2", "AH"}, {"@5", "AH"}, {"a#", "AH"}, {"o@", "AO R"}, {"e", "EH"}, {"o", "OW"}, {"O", "AO"},
      {"A", "AA"}, {"aa", "AA"}, {"3:r", "ER"}, {"i:@", "IY AH"}, {"u", "UW"}, {"W", "W"}, {"x", "K"}, {"?", ""}};
  return m;
}
}  // namespace

std::optional<std::string> Recognizer::pronounce(const std::string& word) {
  Synthesizer start;  // initializes espeak-ng
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  espeak_SetVoiceByName("en-us");
  const void* text = word.c_str();
  // Mode: espeak's phoneme names (bit 0), separated by '_' (bits 8..23).
  const char* ph = espeak_TextToPhonemes(&text, espeakCHARS_UTF8, ('_' << 8) | 0x01);
  if (!ph) return std::nullopt;
  std::string s(ph);
  // Strip stress marks and split on the separators.
  std::string out;
  std::string token;
  auto flush = [&]() -> bool {
    if (token.empty()) return true;
    const auto it = espeak_to_arpabet().find(token);
    if (it == espeak_to_arpabet().end()) return false;
    if (!it->second.empty()) out += (out.empty() ? "" : " ") + it->second;
    token.clear();
    return true;
  };
  for (const char c : s) {
    if (c == '\'' || c == ',' || c == '%' || c == '=') continue;
    if (c == '_' || c == ' ') {
      if (!flush()) return std::nullopt;
    } else {
      token += c;
    }
  }
  if (!flush() || out.empty()) return std::nullopt;
  return out;
}

namespace {

// The level of each word of the best path [dB against the loudest word]: its loudest frame's RMS in `audio`
// (16 kHz, 100 frames a second, as decoded). Silences, fillers and the sentence's ends are no words.
std::vector<double> word_levels(ps_decoder_t* ps, const Audio& audio, std::vector<double>& seconds) {
  std::vector<double> db;
  seconds.clear();
  constexpr std::size_t samples_per_frame = 160;
  for (ps_seg_t* seg = ps_seg_iter(ps); seg; seg = ps_seg_next(seg)) {
    const std::string word = ps_seg_word(seg);
    if (word.empty() || word[0] == '<' || word[0] == '[' || word[0] == '+' || word == "(NULL)") continue;
    int sf = 0, ef = 0;
    ps_seg_frames(seg, &sf, &ef);
    const std::size_t from = std::min(audio.samples.size(), std::size_t(std::max(sf, 0)) * samples_per_frame),
                      to = std::min(audio.samples.size(), std::size_t(std::max(ef + 1, 0)) * samples_per_frame);
    // Its loudest frame: a word's vowel, which even a word of fricatives ("is") has, as loud as the talker speaks.
    double loudest = 1e-3;
    for (std::size_t f = from; f < to; f += samples_per_frame) {
      double power = 0.0;
      const std::size_t end = std::min(to, f + samples_per_frame);
      for (std::size_t i = f; i < end; ++i) power += double(audio.samples[i]) * audio.samples[i];
      loudest = std::max(loudest, power / double(end - f));
    }
    db.push_back(10.0 * std::log10(loudest));
    seconds.push_back(double(ef - sf + 1) / 100.0);
  }
  if (db.empty()) return db;
  const double loudest = *std::max_element(db.begin(), db.end());
  for (double& d : db) d -= loudest;
  return db;
}

}  // namespace

Recognition Recognizer::recognize(const Audio& audio, int alternatives) {
  impl_->last_text.clear();  // next_best: of this utterance or of none
  Recognition r;
  r.audio_seconds = audio.seconds();
  r.audio = check_audio(audio, impl_->params.audio);
  if (r.audio.status != AudioStatus::ok) {
    r.status = RecognitionStatus::rejected_audio;
    r.message = r.audio.message;
    return r;
  }
  if (!impl_->has_grammar) throw InputError("speech: no grammar set");
  const auto t0 = std::chrono::steady_clock::now();
  // The other front ends decode beside this one (each its own decoder), and are waited for on every path out.
  std::vector<std::future<Recognition>> checking;
  for (auto& check : impl_->checks)
    checking.push_back(std::async(std::launch::async, [&check, &audio] { return check->recognize(audio); }));
  std::vector<Recognition> others;  // what they heard, once waited for
  const auto checked = [&checking, &others]() -> const std::vector<Recognition>& {
    for (auto& f : checking)
      if (f.valid()) others.push_back(f.get());
    return others;
  };
  // Every way out but the one that accepts: the text dropped, why said.
  const auto refuse = [&](RecognitionStatus status, std::string message) {
    checked();
    r.decode_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.status = status;
    r.message = std::move(message);
    r.text.clear();
    return r;
  };
  Audio a = impl_->params.denoise.enabled ? denoise(resample(audio, 16000), impl_->params.denoise) : resample(audio, 16000);
  if (impl_->own_dither) {
    // As PocketSphinx's dither: one in four samples up by one; seeded afresh, so the same audio is heard the same.
    std::mt19937 rng(std::uint32_t(impl_->params.dither_seed));
    for (auto& s : a.samples)
      if (rng() % 4 == 0 && s < 32767) ++s;
  }
  ps_start_utt(impl_->ps);
  ps_process_raw(impl_->ps, a.samples.data(), a.samples.size(), FALSE, TRUE);
  ps_end_utt(impl_->ps);
  int32 score = 0;
  const char* hyp = ps_get_hyp(impl_->ps, &score);
  if (!hyp || !*hyp) return refuse(RecognitionStatus::no_match, "nothing the robot understands was heard");
  r.text = hyp;
  if (through_garbage(r.text)) return refuse(RecognitionStatus::out_of_grammar, "what was heard is no command the robot knows");
  r.word_levels_db = word_levels(impl_->ps, a, r.word_seconds);
  r.status = RecognitionStatus::recognized;
  // The last word, when it is long enough to count: another talker heard on where the command ends. (Not every
  // word: a voice's first or reduced words can be far quieter than its stressed ones, and a segmentation may give
  // the first word the silence before it.)
  const std::size_t quiet = r.word_levels_db.empty() || r.word_seconds.back() < impl_->params.background_min_seconds
                                ? r.word_levels_db.size()
                                : r.word_levels_db.size() - 1;
  if (impl_->params.background_db > 0.0 && quiet < r.word_levels_db.size() &&
      r.word_levels_db[quiet] <= -impl_->params.background_db) {
    const auto words = words_of(r.text);
    return refuse(RecognitionStatus::unsure,
                  fmt::format("the robot is not sure what it heard: in '{}', '{}' is {:.0f} dB below the loudest word, "
                              "as quiet as background speech", r.text, quiet < words.size() ? words[quiet] : "a word",
                              -r.word_levels_db[quiet]));
  }
  bool agree = true;
  for (const Recognition& other : checked()) {
    r.checks.push_back(other.status == RecognitionStatus::recognized ? other.text : std::string());
    agree = agree && r.checks.back() == r.text;
  }
  if (!agree)
    return refuse(RecognitionStatus::unsure,
                  fmt::format("the robot is not sure what it heard: '{}', or '{}'", r.text, fmt::join(r.checks, "', or '")));
  impl_->last_text = r.text;
  if (alternatives > 0) r.alternatives = next_best(alternatives);
  r.decode_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<std::string> Recognizer::next_best(int n) {
  std::vector<std::string> out;
  if (n <= 0 || impl_->last_text.empty()) return out;
  // The lattice's paths best first (A*): the same words by another segmentation count once. The search is
  // bounded, since a path may repeat the ones before it many times.
  std::set<std::string> seen = {impl_->last_text};
  ps_nbest_t* nb = ps_nbest(impl_->ps);  // at its first path; freed by ps_nbest_next after its last
  for (int paths = 0; nb && paths < 200 * n; ++paths, nb = ps_nbest_next(nb)) {
    int32 path_score = 0;
    const char* text = ps_nbest_hyp(nb, &path_score);
    if (text && *text && !through_garbage(text) && seen.insert(text).second) out.emplace_back(text);
    if (int(out.size()) == n) break;
  }
  if (nb) ps_nbest_free(nb);
  return out;
}

}  // namespace ris::speech
