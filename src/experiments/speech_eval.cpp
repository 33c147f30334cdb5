#include "ris/experiments/speech_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <random>
#include <sstream>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/core/text.h"
#include "ris/dialogue/state_machine.h"
#include "ris/experiments/plot.h"
#include "ris/experiments/report_files.h"
#include "ris/experiments/token_test.h"
#include "ris/sim/tabletop_scene.h"
#include "ris/speech/adaptation.h"
#include "ris/speech/grammar.h"

namespace ris::experiments {

std::vector<speech::Voice> held_out_voices() {
  return {{"en-us+f2", 175, 50},         {"en-us", 175, 50},           {"en-us+f4", 175, 50},
          {"en-us+m3", 175, 50},         {"flite:slt", 175, 50},       {"flite:kal16", 175, 50},
          {"flite:awb", 175, 50},        {"flite:rms", 175, 50},       {"festival:kal_diphone", 175, 50},
          {"festival:cmu_us_slt_arctic_hts", 175, 50}};
}

void SpeechEvalParams::validate() const {
  if (voices.empty()) throw InputError("speech eval: no voice");
  for (const auto& v : voices) v.validate();
  if (grammar != "full" && grammar != "test")
    throw InputError(fmt::format("speech eval: grammar = '{}' must be full or test", printable(grammar)));
  if (items < 1 || items > kItemCount)
    throw InputError(fmt::format("speech eval: items = {} must be in 1..{}", items, kItemCount));
  recognizer.validate();
  enrollment.validate();
  for (const auto& n : noises)
    if (n != "white" && n != "babble") throw InputError(fmt::format("speech eval: noise '{}' must be white or babble", printable(n)));
  for (const double snr : snrs_db)
    if (!(snr >= -10.0 && snr <= 60.0)) throw InputError(fmt::format("speech eval: SNR {} dB must be in [-10, 60]", snr));
  if (!noises.empty() && snrs_db.empty()) throw InputError("speech eval: noises need at least one SNR");
  if (noise_only < 0 || noise_only > 1000) throw InputError(fmt::format("speech eval: noise_only = {} must be in 0..1000", noise_only));
  for (const double g : garbage_sweep)
    if (!(g >= 0.0 && g <= 1.0))
      throw InputError(fmt::format("speech eval: garbage probability {} in the sweep must be in [0, 1]", g));
}

namespace {

// The State Machine's robot here: nothing is acted on, only heard.
struct Listener : dialogue::Robot {
  dialogue::Outcome teach(const std::vector<std::string>&) override { return {}; }
  dialogue::Outcome touch(const std::vector<std::vector<std::string>>&) override { return {}; }
  dialogue::Outcome imagine(const std::vector<std::string>&) override { return {}; }
};

double power(const std::vector<std::int16_t>& x) {
  double p = 0.0;
  for (const auto v : x) p += double(v) * v;
  return x.empty() ? 0.0 : p / double(x.size());
}

// `speech` with `noise` (looped to its length) scaled to `snr_db` below it.
speech::Audio mixed(const speech::Audio& speech, const std::vector<double>& noise, double snr_db) {
  speech::Audio out = speech;
  double pn = 0.0;
  for (std::size_t i = 0; i < speech.samples.size(); ++i) pn += noise[i % noise.size()] * noise[i % noise.size()];
  pn /= double(std::max<std::size_t>(1, speech.samples.size()));
  const double gain = pn > 0 ? std::sqrt(power(speech.samples) / pn / std::pow(10.0, snr_db / 10.0)) : 0.0;
  for (std::size_t i = 0; i < out.samples.size(); ++i)
    out.samples[i] = std::int16_t(std::clamp(std::lround(speech.samples[i] + gain * noise[i % noise.size()]), -32768L, 32767L));
  return out;
}

// Noise of `kind` at least `n` samples long: Gaussian, or four of `others` (but the one at `except`) summed from
// random offsets.
std::vector<double> make_noise(const std::string& kind, std::size_t n, const std::vector<speech::Audio>& others,
                               std::mt19937_64& rng, std::size_t except = std::size_t(-1)) {
  std::vector<double> x(std::max<std::size_t>(n, 1), 0.0);
  if (kind == "white") {
    std::normal_distribution<double> g(0.0, 1000.0);
    for (auto& v : x) v = g(rng);
    return x;
  }
  for (int k = 0; k < 4; ++k) {
    std::size_t pick = std::uniform_int_distribution<std::size_t>(0, others.size() - 1)(rng);
    if (pick == except && others.size() > 1) pick = (pick + 1) % others.size();
    const auto& o = others[pick].samples;
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, o.size() - 1)(rng);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += o[(at + i) % o.size()];
  }
  return x;
}

// An utterance or clip kept to be decoded again for the rejection curve.
struct Clip {
  std::size_t voice = 0;  // whose model hears it
  std::string noise;
  double snr_db = 0.0;
  std::string text;  // empty: no speech
  speech::Audio audio;
};

HeardSample sample_of(const Clip& clip, const speech::RecognizerParams& by, const speech::Recognition& heard) {
  HeardSample h;
  h.noise = clip.noise, h.snr_db = clip.snr_db;
  h.garbage_probability = by.garbage_probability;
  h.cross_check = by.cross_check;
  h.accepted = heard.status == speech::RecognitionStatus::recognized;
  const auto said = speech::words_of(clip.text), got = speech::words_of(heard.text);
  h.speech = !said.empty();
  h.words = int(said.size());
  h.word_errors = h.speech ? speech::word_errors(said, got) : int(got.size());
  h.right = h.accepted && got == said;
  return h;
}

void count(ConditionScore& c, const std::string& text, const speech::Recognition& heard) {
  const auto said = speech::words_of(text), got = speech::words_of(heard.text);
  ++c.utterances;
  c.words += int(said.size());
  if (heard.status != speech::RecognitionStatus::recognized) return;
  ++c.accepted;
  c.accepted_words += int(said.size());
  c.accepted_word_errors += speech::word_errors(said, got);
  if (got != said) ++c.wrong;
}

}  // namespace

SpeechEvalResult run_speech_eval(const SpeechEvalParams& params, const std::function<void(const std::string&)>& progress) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  const auto say = timed_progress(progress);
  SpeechEvalResult r;
  r.params = params;
  // What is said: every token taught, the items, the answers; what is known: the tokens' words.
  std::vector<std::string> utterances, known;
  std::set<std::string> words;
  for (const auto& t : sim::token_test_layout(1).tokens) {
    const auto w = sim::token_words(t);
    utterances.push_back(teaching_of(t));
    words.insert(w.begin(), w.end());
  }
  for (int k = 0; k < params.items; ++k) utterances.push_back(token_test_items()[std::size_t(k)].text);
  utterances.push_back("yes");
  utterances.push_back("no");
  known.assign(words.begin(), words.end());

  Listener robot;
  dialogue::StateMachine machine(robot, {.confirm = false});
  dialogue::VoiceParams vp;
  vp.recognizer = params.recognizer;
  vp.new_words = params.new_words;
  if (params.grammar == "test") {  // nothing but the test's words: no new word is offered either
    vp.vocabulary = {"token", "one"};
    vp.max_description_words = 3;
    vp.new_words.enabled = false;
  }
  // Each voice is heard by the model as shipped, or by the one it enrolled to.
  const ScratchModels scratch;
  std::vector<std::string> robot_words = vp.vocabulary;
  robot_words.insert(robot_words.end(), known.begin(), known.end());
  // The prompts are never the test's commands ("yes" and "no" are read, as every person says them).
  std::vector<std::string> commands;
  for (const auto& u : utterances)
    if (u != "yes" && u != "no") commands.push_back(u);
  std::vector<std::string> models;
  auto session_of = [&](std::size_t voice, double garbage, bool cross_check) {
    dialogue::VoiceParams v = vp;
    v.recognizer.garbage_probability = garbage;
    v.recognizer.cross_check = cross_check;
    if (!models[voice].empty()) v.recognizer.model_dir = models[voice];
    return std::make_unique<dialogue::VoiceSession>(machine, [&known] { return known; }, v);
  };
  speech::Synthesizer synthesizer;
  std::mt19937_64 rng(derive_seed(params.seed, "speech eval noise"));
  std::vector<speech::Audio> first_voice;  // its utterances, for the noise alone
  std::vector<Clip> clips;  // kept for the sweep only
  auto keep = [&](Clip clip, const speech::Recognition& heard) {
    r.samples.push_back(sample_of(clip, params.recognizer, heard));
    if (!params.garbage_sweep.empty() || params.cross_check_sweep) clips.push_back(std::move(clip));
  };
  std::unique_ptr<dialogue::VoiceSession> first_session;
  for (std::size_t index = 0; index < params.voices.size(); ++index) {
    const auto& voice = params.voices[index];
    VoiceScore s;
    s.voice = voice;
    s.enrollment = enroll_person(params.enrollment, {voice}, robot_words, commands, {},
                                 scratch(fmt::format("{}-{}", index, voice.name)), voice.name);
    models.push_back(s.enrollment.model_dir.string());
    if (s.enrollment.utterances > 0)
      say(fmt::format("{}@{} enrolled: {} prompts ({:.0f} s of speech), {} aligned, adapted by {} in {:.1f} s", voice.name,
                      voice.rate_wpm, s.enrollment.utterances, s.enrollment.audio_seconds, s.enrollment.aligned,
                      s.enrollment.method, s.enrollment.seconds));
    std::unique_ptr<dialogue::VoiceSession> own = session_of(index, params.recognizer.garbage_probability, params.recognizer.cross_check);
    dialogue::VoiceSession& session = *own;
    std::vector<speech::Audio> said;
    for (const auto& text : utterances) said.push_back(synthesizer.speak(text, voice));
    if (first_voice.empty()) first_voice = said;
    for (std::size_t u = 0; u < utterances.size(); ++u) {
      const std::string& text = utterances[u];
      const speech::Recognition heard = session.recognize(said[u]);
      keep({index, "clean", 0.0, text, said[u]}, heard);
      const auto said = speech::words_of(text), got = speech::words_of(heard.text);
      ++s.utterances;
      s.words += int(said.size());
      s.word_errors += speech::word_errors(said, got);
      s.audio_seconds += heard.audio_seconds;
      s.decode_seconds += heard.decode_seconds;
      if (heard.status != speech::RecognitionStatus::recognized) ++s.rejected;
      else if (got != said) ++s.wrong;
      if (got != said && s.misheard.size() < 20) s.misheard.emplace_back(text, heard.text);
    }
    say(fmt::format("{}@{}: WER {:.2f} % ({} of {} words), {} wrong and {} rejected of {} utterances", voice.name,
                    voice.rate_wpm, 100.0 * s.wer(), s.word_errors, s.words, s.wrong, s.rejected, s.utterances));
    for (const auto& noise : params.noises)
      for (const double snr : params.snrs_db) {
        ConditionScore c;
        c.noise = noise, c.snr_db = snr;
        for (std::size_t u = 0; u < utterances.size(); ++u) {  // babble: the other utterances
          Clip clip{index, noise, snr, utterances[u], mixed(said[u], make_noise(noise, said[u].samples.size(), said, rng, u), snr)};
          const speech::Recognition heard = session.recognize(clip.audio);
          count(c, utterances[u], heard);
          keep(std::move(clip), heard);
        }
        say(fmt::format("{}@{} in {} noise at {:g} dB: {} of {} accepted, WER of the accepted {:.2f} %, {} wrong commands",
                        voice.name, voice.rate_wpm, noise, snr, c.accepted, c.utterances, 100.0 * c.accepted_wer(), c.wrong));
        s.noisy.push_back(c);
      }
    r.voices.push_back(std::move(s));
    if (!first_session) first_session = std::move(own);
  }
  dialogue::VoiceSession& session = *first_session;  // the first voice's person, for the noise alone
  // Noise alone, at the level it has at the first ratio beside an utterance of the first voice, and silence.
  if (!params.noises.empty() && params.noise_only > 0) {
    const std::vector<speech::Audio>& said = first_voice;
    const int rate = said.front().sample_rate;
    const std::size_t n = std::size_t(1.5 * rate);
    for (const auto& noise : params.noises) {
      SpeechEvalResult::NoiseOnly q{noise, 0, 0};
      for (int k = 0; k < params.noise_only; ++k) {
        speech::Audio quiet;
        quiet.sample_rate = rate;
        quiet.samples.assign(n, 0);
        // The noise as loud as beside the k-th utterance at the first ratio.
        const speech::Audio& beside = said[std::size_t(k) % said.size()];
        const std::vector<double> x = make_noise(noise, n, said, rng);
        double px = 0.0;
        for (const double v : x) px += v * v;
        px /= double(n);
        const double gain = std::sqrt(power(beside.samples) / px / std::pow(10.0, params.snrs_db.front() / 10.0));
        for (std::size_t i = 0; i < n; ++i) quiet.samples[i] = std::int16_t(std::clamp(std::lround(gain * x[i]), -32768L, 32767L));
        ++q.clips;
        const speech::Recognition heard = session.recognize(quiet);
        q.rejected += heard.status != speech::RecognitionStatus::recognized;
        keep({0, noise + " alone", 0.0, "", quiet}, heard);
      }
      r.noise_only.push_back(q);
    }
    SpeechEvalResult::NoiseOnly silence{"silence", 0, 0};
    for (int k = 0; k < params.noise_only; ++k) {
      speech::Audio quiet;
      quiet.sample_rate = rate;
      quiet.samples.assign(n, 0);
      ++silence.clips;
      const speech::Recognition heard = session.recognize(quiet);
      silence.rejected += heard.status != speech::RecognitionStatus::recognized;
      keep({0, "silence", 0.0, "", quiet}, heard);
    }
    r.noise_only.push_back(silence);
    for (const auto& q : r.noise_only) say(fmt::format("{} alone: {} of {} clips rejected", q.noise, q.rejected, q.clips));
  }
  // The same audio again with each other garbage probability, and with the cross-check switched.
  std::vector<std::pair<double, bool>> settings;
  std::set<double> garbage(params.garbage_sweep.begin(), params.garbage_sweep.end());
  garbage.insert(params.recognizer.garbage_probability);
  for (const bool check : {params.recognizer.cross_check, !params.recognizer.cross_check}) {
    if (check != params.recognizer.cross_check && !params.cross_check_sweep) continue;
    for (const double g : garbage)
      if (g != params.recognizer.garbage_probability || check != params.recognizer.cross_check) settings.emplace_back(g, check);
  }
  for (const auto& setting : settings) {
    const double g = setting.first;
    const bool check = setting.second;  // named, not bound: a lambda below takes both
    std::vector<std::unique_ptr<dialogue::VoiceSession>> again(models.size());
    speech::RecognizerParams by = params.recognizer;
    by.garbage_probability = g, by.cross_check = check;
    for (const auto& clip : clips) {
      if (!again[clip.voice]) again[clip.voice] = session_of(clip.voice, g, check);
      r.samples.push_back(sample_of(clip, by, again[clip.voice]->recognize(clip.audio)));
    }
    const RejectionPoint p = [&] {
      for (const auto& q : r.rejection_curve())
        if (q.garbage_probability == g && q.cross_check == check) return q;
      return RejectionPoint{};
    }();
    say(fmt::format("garbage probability {:g}{}: clean rejected {:.1f} %, at {:g} dB {:.1f} % wrong accepted, noise alone "
                    "{:.1f} % rejected", g, check ? ", cross-checked" : "", 100.0 * p.clean_rejected, r.curve_snr_db(),
                    100.0 * p.noisy_wrong, 100.0 * p.alone_rejected));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

RecordedScore recognize_recordings(const std::filesystem::path& dir, const speech::RecognizerParams& params) {
  RecordedScore r;
  r.corpus = dir.string();
  const std::string name = dir.filename().string();
  auto read = [&](const std::string& file) {
    std::ifstream in(dir / file);
    if (!in) throw InputError(fmt::format("recordings: cannot read '{}' (install pocketsphinx-testdata)", (dir / file).string()));
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string gram = read(name + ".gram");
  const std::filesystem::path transcription = dir / (name + ".transcription");
  if (!std::filesystem::is_regular_file(transcription))
    throw InputError(fmt::format("recordings: cannot read '{}' (install pocketsphinx-testdata)", transcription.string()));
  // The grammar's words: what is left of it without the header, the rule names and the operators.
  std::set<std::string> words;
  {
    std::istringstream lines(gram);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.rfind("#", 0) == 0 || line.find("grammar ") != std::string::npos) continue;
      std::string text;
      bool in_name = false;
      for (const char c : line) {
        if (c == '<') in_name = true;
        else if (c == '>') in_name = false, text += ' ';
        else if (!in_name) text += c;
      }
      for (const auto& w : lowercase_words(text, "'"))
        if (w != "public") words.insert(w);
    }
  }
  speech::Recognizer recognizer(params);
  recognizer.set_grammar(gram, {words.begin(), words.end()});
  for (const auto& [id, text] : speech::read_transcription(transcription)) {
    const std::vector<std::string> said = speech::words_of(text);
    const speech::Recognition heard = recognizer.recognize(speech::read_wav(dir / (id + ".wav")));
    ++r.utterances;
    r.words += int(said.size());
    r.word_errors += speech::word_errors(said, speech::words_of(heard.text));
    r.heard.emplace_back(text, heard.text);
  }
  return r;
}

double SpeechEvalResult::curve_snr_db() const {
  const auto& snrs = params.snrs_db;
  if (snrs.empty() || std::find(snrs.begin(), snrs.end(), 10.0) != snrs.end()) return 10.0;
  return snrs.front();
}

std::vector<RejectionPoint> SpeechEvalResult::rejection_curve() const { return rejection_curve(curve_snr_db()); }

std::vector<RejectionPoint> SpeechEvalResult::rejection_curve(double snr_db) const {
  std::set<std::pair<bool, double>> settings;
  for (const auto& h : samples) settings.emplace(h.cross_check, h.garbage_probability);
  std::vector<RejectionPoint> curve;
  for (const auto& [check, g] : settings) {
    RejectionPoint p;
    p.garbage_probability = g;
    p.cross_check = check;
    int clean = 0, noisy = 0, alone = 0, accepted_words = 0, accepted_errors = 0;
    for (const auto& h : samples) {
      if (h.garbage_probability != g || h.cross_check != check) continue;
      if (!h.speech) {
        ++alone;
        p.alone_rejected += !h.accepted;
      } else if (h.noise == "clean") {
        ++clean;
        p.clean_rejected += !h.accepted;
        p.clean_wrong += h.accepted && !h.right;
      } else if (h.snr_db == snr_db) {
        ++noisy;
        p.noisy_rejected += !h.accepted;
        p.noisy_wrong += h.accepted && !h.right;
        if (h.accepted) accepted_words += h.words, accepted_errors += h.word_errors;
      }
    }
    auto share = [](double& x, int n) { x = n ? x / n : 0.0; };
    share(p.clean_rejected, clean), share(p.clean_wrong, clean), share(p.noisy_rejected, noisy), share(p.noisy_wrong, noisy);
    share(p.alone_rejected, alone);
    p.noisy_accepted_wer = accepted_words ? double(accepted_errors) / accepted_words : 0.0;
    curve.push_back(p);
  }
  return curve;
}

cv::Mat SpeechEvalResult::rejection_figure() const { return rejection_figure(curve_snr_db()); }

cv::Mat SpeechEvalResult::rejection_figure(double snr_db) const {
  // A line per measure, and per cross-check (off: bright; on: dark, "checked").
  std::vector<Series> lines;
  const auto curve = rejection_curve(snr_db);
  for (const bool check : {false, true}) {
    if (std::none_of(curve.begin(), curve.end(), [&](const RejectionPoint& p) { return p.cross_check == check; })) continue;
    const double dim = check ? 0.5 : 1.0;
    auto colour = [dim](double b, double g, double r) { return cv::Scalar(b * dim, g * dim, r * dim); };
    // Short labels: the legend is narrow.
    Series wrong{{}, {}, colour(40, 40, 200), 2, check ? fmt::format("wrong {:g} dB, checked", snr_db) : fmt::format("wrong at {:g} dB", snr_db), true};
    Series noise{{}, {}, colour(200, 120, 40), 2, check ? "noise, checked" : "noise accepted", true};
    Series clean{{}, {}, colour(60, 160, 60), 2, check ? "clean wrong, checked" : "clean wrong", true};
    for (const auto& p : curve) {
      if (p.cross_check != check) continue;
      const double x = 100.0 * p.clean_rejected;
      wrong.x.push_back(x), wrong.y.push_back(100.0 * p.noisy_wrong);
      noise.x.push_back(x), noise.y.push_back(100.0 * (1.0 - p.alone_rejected));
      clean.x.push_back(x), clean.y.push_back(100.0 * p.clean_wrong);
    }
    lines.push_back(wrong), lines.push_back(noise), lines.push_back(clean);
  }
  return line_plot(lines,
                   {"", "clean commands rejected [%]", "accepted wrongly [%]"},
                   560, 340);
}

nlohmann::json SpeechEvalResult::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& v : voices) {
    nlohmann::json misheard = nlohmann::json::array();
    for (const auto& [said, heard] : v.misheard) misheard.push_back({{"said", said}, {"heard", heard}});
    list.push_back({{"voice", v.voice.name}, {"rate_wpm", v.voice.rate_wpm}, {"utterances", v.utterances},
                    {"words", v.words}, {"word_errors", v.word_errors}, {"wer", v.wer()}, {"wrong", v.wrong},
                    {"rejected", v.rejected}, {"real_time_factor", v.real_time_factor()}, {"misheard", misheard}});
    nlohmann::json noisy = nlohmann::json::array();
    for (const auto& c : v.noisy)
      noisy.push_back({{"noise", c.noise}, {"snr_db", c.snr_db}, {"utterances", c.utterances}, {"accepted", c.accepted},
                       {"accepted_wer", c.accepted_wer()}, {"wrong", c.wrong}});
    list.back()["noisy"] = noisy;
    if (v.enrollment.utterances > 0) {
      list.back()["enrollment"] = v.enrollment.to_json();
      list.back()["enrollment"].erase("model_dir");  // a temporary folder
    }
  }
  nlohmann::json alone = nlohmann::json::array();
  for (const auto& q : noise_only) alone.push_back({{"noise", q.noise}, {"clips", q.clips}, {"rejected", q.rejected}});
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& p : rejection_curve())
    curve.push_back({{"garbage_probability", p.garbage_probability}, {"cross_check", p.cross_check}, {"clean_rejected", p.clean_rejected}, {"clean_wrong", p.clean_wrong},
                     {"noisy_rejected", p.noisy_rejected}, {"noisy_wrong", p.noisy_wrong},
                     {"noisy_accepted_wer", p.noisy_accepted_wer}, {"alone_rejected", p.alone_rejected}});
  return {{"params", params.to_json()}, {"voices", list},         {"noise_only", alone},
          {"rejection_curve_snr_db", curve_snr_db()}, {"rejection_curve", curve}, {"seconds", seconds}};
}

std::string SpeechEvalResult::to_markdown() const {
  std::string md;
  if (params.enrollment.prompts > 0)
    md += fmt::format("Each voice enrolled first: {} prompts of {} words, the model adapted by {}.\n\n",
                      params.enrollment.prompts, params.enrollment.words, params.enrollment.adaptation.method);
  md += fmt::format("| voice ({} grammar) | utterances | WER | wrong | rejected | real-time factor |\n"
                    "|---|---|---|---|---|---|\n",
                    params.grammar);
  for (const auto& v : voices)
    md += fmt::format("| {}@{} | {} | {:.2f} % ({}/{}) | {} | {} | {:.3f} |\n", v.voice.name, v.voice.rate_wpm,
                      v.utterances, 100.0 * v.wer(), v.word_errors, v.words, v.wrong, v.rejected, v.real_time_factor());
  if (!params.noises.empty()) {
    md += "\n| voice | noise | SNR | accepted | WER of the accepted | wrong commands accepted |\n|---|---|---|---|---|---|\n";
    for (const auto& v : voices)
      for (const auto& c : v.noisy)
        md += fmt::format("| {}@{} | {} | {:g} dB | {}/{} | {:.2f} % | {} ({:.1f} %) |\n", v.voice.name, v.voice.rate_wpm,
                          c.noise, c.snr_db, c.accepted, c.utterances, 100.0 * c.accepted_wer(), c.wrong,
                          c.utterances ? 100.0 * c.wrong / c.utterances : 0.0);
    md += "\n| alone | clips | rejected |\n|---|---|---|\n";
    for (const auto& q : noise_only) md += fmt::format("| {} | {} | {} |\n", q.noise, q.clips, q.rejected);
  }
  if (rejection_curve().size() > 1) {
    const double snr = curve_snr_db();
    md += fmt::format("\nRejection by the garbage model, a row per probability (and the cross-check), noisy utterances at "
                      "{0:g} dB:\n\n"
                      "| garbage probability | cross-check | clean rejected | clean wrong | {0:g} dB rejected | {0:g} dB wrong accepted | "
                      "{0:g} dB WER of the accepted | noise alone and silence rejected |\n|---|---|---|---|---|---|---|---|\n",
                      snr);
    for (const auto& p : rejection_curve())
      md += fmt::format("| {:g} | {} | {:.1f} % | {:.1f} % | {:.1f} % | {:.1f} % | {:.2f} % | {:.1f} % |\n", p.garbage_probability,
                        p.cross_check ? "on" : "off", 100.0 * p.clean_rejected, 100.0 * p.clean_wrong, 100.0 * p.noisy_rejected, 100.0 * p.noisy_wrong,
                        100.0 * p.noisy_accepted_wer, 100.0 * p.alone_rejected);
  }
  for (const auto& v : voices)
    for (const auto& [said, heard] : v.misheard)
      md += fmt::format("\n- {}: '{}' heard as '{}'", v.voice.name, said, heard.empty() ? "(nothing)" : heard);
  return md + "\n";
}

}  // namespace ris::experiments
