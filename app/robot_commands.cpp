// The whole robot: ris token-test (the main job), ris shell (a text session), ris listen (speech from WAV files,
// a raw stream or the microphone).
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "scene_option.h"
#include "modules.h"
#include "ris/core/error.h"
#include "ris/dialogue/voice.h"
#include "ris/experiments/token_test.h"
#include "ris/robot/session.h"
#include "ris/speech/adaptation.h"
#include "ris/speech/audio.h"
#include "ris/speech/audio_device.h"
#include "ris/core/text.h"
#include "ris/language/language.h"
#include "ris/speech/utterances.h"
#include "ris/vision/image_features.h"

namespace ris::app {

namespace {

struct TokenTestCmd {
  std::uint64_t seed = 1;
  std::string seeds;
  bool text = false, no_confirm = false, no_sweep = false, no_audio = false, json = false, quiet = false;
  int items = experiments::TokenTestParams{}.items;
  int relation_demonstrations = experiments::TokenTestParams{}.relation_demonstrations;
  int combinations = experiments::TokenTestParams{}.combinations;
  std::string relations = "learnt";
  std::string world = "realistic";
  std::string out = "out/token_test";
  std::string vocabulary;
  std::vector<std::string> voices;
  std::string grammar = "full";
  double repeat_slowdown = experiments::TokenTestParams{}.repeat_slowdown;
  experiments::EnrollmentParams enrollment;
  PredictArgs predict;
};

void register_token_test(CLI::App& app) {
  auto a = std::make_shared<TokenTestCmd>();
  CLI::App* c = app.add_subcommand("token-test", "Thesis 7.5: the Token Test end to end in the simulated world (speech, "
                                                 "State Machine, camera, arm); writes a report");
  c->add_option("--seed", a->seed, "Seed of the layout, the view, the training distances and the voices")->capture_default_str();
  c->add_option("--seeds", a->seeds, "Run several seeds (A-B or A,B,C): the report shows the first with the sweeps, and "
                                     "the scores of all");
  c->add_option("--world", a->world, "ideal or realistic (the robot calibrates its camera hand-eye once and carries it to every view)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  c->add_flag("--text", a->text, "Skip speech: commands go to the State Machine as text");
  c->add_flag("--no-confirm", a->no_confirm, "Act without repeating each command and waiting for yes");
  c->add_option("--items", a->items, "Ask items 1..N (23: the thesis' test; 24 to 36 act on the tokens)")
      ->check(CLI::Range(1, int(experiments::token_test_items().size())))
      ->capture_default_str();
  c->add_option("--relation-demonstrations", a->relation_demonstrations,
                "How many times training shows each relation (on, next to, away from, between)")
      ->check(CLI::Range(0, 20))
      ->capture_default_str();
  c->add_option("--combinations", a->combinations,
                "After the items, ask this many new commands made from part 6's templates with other tokens, scored apart")
      ->check(CLI::Range(0, 500))
      ->capture_default_str();
  c->add_option("--relations", a->relations, "Where part 6 puts tokens: learnt (from the demonstrations) or fixed "
                                             "(geometric definitions, the baseline)")
      ->check(CLI::IsMember({"learnt", "fixed"}))
      ->capture_default_str();
  c->add_option("--vocabulary", a->vocabulary, "The person's words for the tokens and the language of the commands: a "
                                               "JSON file (examples/vocabularies/: synonyms.json, spanish.json)");
  c->add_option("--voice", a->voices, "The person's voice, NAME or NAME@WPM, taken in turn when repeated: espeak-ng's "
                                      "(en-us+f2), flite:NAME (slt, kal16, awb, rms) or festival:NAME (kal_diphone, "
                                      "cmu_us_slt_arctic_hts); default en-us+f2 and en-us+m6 at 150 and 175 wpm");
  c->add_option("--repeat-slowdown", a->repeat_slowdown,
                "A misheard command is said again this much slower per repeat (0: the same audio again)")
      ->check(CLI::Range(0.0, 0.3))
      ->capture_default_str();
  c->add_option("--grammar", a->grammar, "What the recognizer hears by: full (ris listen's: its default vocabulary "
                                        "and every word known), test (only the test's words) or taught (ris listen's "
                                        "without the person's words: the robot learns new ones by voice)")
      ->check(CLI::IsMember({"full", "test", "taught"}))
      ->capture_default_str();
  c->add_flag("--no-sweep", a->no_sweep, "Skip the parameter sweeps (Tables 7.5 and 7.6)");
  c->add_option("--enroll", a->enrollment.prompts, "The person first reads this many prompts of the robot's words "
                                                 "(never their own) and is heard by a model adapted to them (0: none)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  c->add_option("--enroll-words", a->enrollment.words, "The prompts' words: commands or other (no word the test says)")
      ->check(CLI::IsMember({"commands", "other"}));
  c->add_flag("--no-audio", a->no_audio, "Do not keep the utterances as WAV files");
  c->add_option("--out", a->out, "Folder of report.md, the figures, audio/ and knowledge.db")->capture_default_str();
  c->add_option("-a,--algorithm", a->predict.algorithm, "Who answers: contextual (ris, default), enhanced or basic")
      ->capture_default_str();
  c->add_option("--config", a->predict.config_file, "JSON predictor parameters (PredictorConfig)");
  c->add_flag("--json", a->json, "Print a JSON summary");
  c->add_flag("-q,--quiet", a->quiet, "No progress lines");
  c->callback([a, c] {
    if (c->count("--seed") && !a->seeds.empty()) throw InputError("ris token-test: give --seed or --seeds, not both");
    const std::vector<std::uint64_t> seeds = a->seeds.empty() ? std::vector<std::uint64_t>{a->seed} : parse_seeds(a->seeds);
    experiments::TokenTestParams params;
    params.world = a->world;
    params.speech = !a->text;
    params.grammar = a->grammar;
    params.repeat_slowdown = a->repeat_slowdown;
    params.enrollment = a->enrollment;
    params.confirm = !a->no_confirm;
    params.items = a->items;
    params.relation_demonstrations = a->relation_demonstrations;
    params.combinations = a->combinations;
    params.robot.relations.method = inference::kRelationMethods.parse(a->relations, "relations");
    params.predictor = a->predict.algorithm;
    params.config = read_predictor_config(a->predict.config_file, params.config);
    if (!a->vocabulary.empty()) params.vocabulary = experiments::PersonWords::read(a->vocabulary);
    if (!a->voices.empty()) {
      params.voices.clear();
      for (const auto& v : a->voices) params.voices.push_back(speech::Voice::parse(v));
    }
    const std::filesystem::path out(a->out);
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw InputError(fmt::format("ris token-test: cannot create '{}': {}", a->out, ec.message()));
    const auto progress = [a](const std::string& line) {
      if (!a->quiet) std::cerr << line << "\n";
    };
    if (a->no_sweep) params.skip_sweeps();
    if (params.speech && !a->no_audio) {
      params.audio_dir = out / "audio";
      std::filesystem::remove_all(params.audio_dir, ec);
    }
    grounding::remove_store(out / "knowledge.db");
    grounding::remove_store(experiments::relations_store_path(out / "knowledge.db"));
    experiments::TokenTestResult first_result;
    const experiments::TokenTestSeeds runs =
        experiments::run_token_test_seeds(params, seeds, out / "knowledge.db", out, first_result, progress);
    const experiments::TokenTestResult* first = &first_result;
    const auto files = experiments::write_token_test_report(*first, out, seeds.size() > 1 ? runs.to_markdown() : "");
    if (a->json) {
      nlohmann::json j = first->to_json();
      j["report"] = (out / "report.md").string();
      j.update(runs.to_json());
      std::cout << j.dump(2) << "\n";
      return;
    }
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      std::string line = fmt::format("seed {}: {} {:g}/{}, {} {:g}/{}", seeds[k], runs.ours_name, runs.ours[k], runs.items,
                                     runs.thesis_name, runs.thesis[k], runs.items);
      if (runs.acted) line += fmt::format("; acting items {:g} vs {:g} of {}", runs.ours_acted[k], runs.thesis_acted[k], runs.acted);
      if (runs.combinations)
        line += fmt::format("; new combinations {:g} vs {:g} of {}", runs.ours_new[k], runs.thesis_new[k], runs.combinations);
      std::cout << line << "\n";
    }
    if (seeds.size() > 1) {
      std::cout << fmt::format("median {:g} (lowest {:g}) vs {:g} (lowest {:g})\n", runs.median_ours(), runs.lowest_ours(),
                               runs.median_thesis(), runs.lowest_thesis());
      if (runs.total_words() > 0)
        std::cout << fmt::format("speech over all seeds: WER {:.2f} % ({} of {} words)\n",
                                 100.0 * runs.total_word_errors() / runs.total_words(), runs.total_word_errors(),
                                 runs.total_words());
    }
    if (first->params.speech && first->recognized_words > 0)
      std::cout << fmt::format("speech: WER {:.2f} % over {} words, real-time factor {:.3f}\n",
                               100.0 * first->word_errors / first->recognized_words, first->recognized_words,
                               first->audio_seconds > 0 ? first->decode_seconds / first->audio_seconds : 0.0);
    std::cout << fmt::format("seed {} took {:.1f} s; report {} ({} files)\n", seeds[0], first->seconds,
                             (out / "report.md").string(), files.size());
  });
}

// ---- ris shell and ris listen: the robot in a scene, with a knowledge store ----------------------------------

struct SessionArgs {
  StoreArgs store;
  PredictArgs predict;
  std::string scene = "token-test:1";
  sim::WorldSetup world;
  bool confirm = false;
  std::string say_dir;  // WAV of each reply
  std::string out = "out/shell";  // imagined images
  std::string speak = "off";      // replies to the sound card: on, off, auto (when there is one)
  std::string record;             // every motion of the session, as a video or PNG folder
  double fps = 25.0;
  std::string language = "en";
};

void add_session_options(CLI::App& c, SessionArgs& a) {
  add_db_option(c, a.store);
  add_predict_options(c, a.predict);
  c.add_option("--scene", a.scene, kSceneHelp)->capture_default_str();
  add_world_options(c, a.world);
  c.add_option("--out", a.out, "Folder for the images of what the robot imagines")->capture_default_str();
  c.add_option("--record", a.record, "Record every motion of the arm in the session: a .mp4/.avi video or a folder of PNG frames");
  c.add_option("--fps", a.fps, "Frames per simulated second for --record")->capture_default_str();
  c.add_option("--language", a.language, "The commands' language: en, es, or a language table's JSON file (typed; "
                                         "speech is English)")->capture_default_str();
  c.add_option("--say-dir", a.say_dir, "Write each reply, spoken by espeak-ng, as a WAV file in this folder")
      ->capture_default_str();
  c.add_option("--speak", a.speak, "Play each reply on the sound card (ALSA 'default'): on, off, or auto (when there is one)")
      ->check(CLI::IsMember({"on", "off", "auto"}))
      ->capture_default_str();
}

// The session the options describe; prints its notices.
std::unique_ptr<robot::Session> open_session(const SessionArgs& a) {
  robot::SessionParams p;
  p.db = a.store.db;
  p.predictor = a.predict.algorithm;
  p.predictor_config = read_predictor_config(a.predict.config_file);
  p.scene = a.scene;
  p.world = a.world;
  p.confirm = a.confirm;
  p.language = a.language;
  p.image_dir = a.out;
  p.reply_dir = a.say_dir;
  p.speak = robot::kSpeakModes.parse(a.speak, "--speak");
  p.watching.record = a.record;
  p.watching.fps = a.fps;
  auto s = std::make_unique<robot::Session>(p);
  for (const auto& n : s->notices()) std::cerr << n << "\n";
  return s;
}

// Prints the reply, and speaks it where asked.
void reply(robot::Session& s, const dialogue::Turn& t) {
  std::cout << "robot: " << t.reply << "\n" << std::flush;
  s.say(t.reply);
}

void register_shell(CLI::App& app) {
  auto a = std::make_shared<SessionArgs>();
  auto file = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("shell", "A text session with the robot in the simulated world: this is a ..., touch "
                                            "the ... [and the ...], imagine a ..., yes, no");
  add_session_options(*c, *a);
  c->add_flag("--confirm", a->confirm, "Repeat each command and wait for yes or no (the thesis' dialogue)");
  c->add_option("--file", *file, "Read the commands from this file (one per line, # comments) instead of the terminal");
  c->callback([a, file] {
    const auto session = open_session(*a);
    robot::Session& s = *session;
    std::ifstream in;
    if (!file->empty()) {
      in.open(*file);
      if (!in) throw InputError(fmt::format("--file '{}' cannot be read", *file));
    }
    std::istream& lines = file->empty() ? std::cin : in;
    const bool interactive = file->empty();
    if (interactive)
      std::cout << fmt::format("ris shell: {} words known in {}; the camera sees the scene '{}'. Ctrl-D ends.\n",
                               s.store().cloud().word_count(), a->store.db, a->scene);
    std::string line;
    while (true) {
      if (interactive) std::cout << "you: " << std::flush;
      if (!std::getline(lines, line)) break;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      if (!interactive) std::cout << "you: " << line << "\n";
      reply(s, s.hear(line));
    }
    if (interactive) std::cout << "\n";
    if (!a->record.empty()) std::cout << fmt::format("the session's motions: {}\n", s.recording_summary().substr(2));
  });
}

struct ListenArgs {
  std::vector<std::string> wavs;
  std::string raw;          // raw 16-bit mono PCM: a file or "-" (stdin)
  int rate = 16000;
  std::string mic;          // ALSA capture device
  bool use_mic = false;
  double seconds = 0.0;     // microphone: stop after this long (0: until interrupted)
  double garbage = 0.0;     // the garbage model's probability per phone (0: none)
  bool denoise = false;     // ris' speech enhancement before PocketSphinx
  bool cross_check = false;  // reject what three front ends do not hear alike
  double background_db = 0.0;  // reject an utterance whose last word is this far below its loudest (0: off)
  bool new_words = true;    // teaching words the robot has never heard (dialogue::NewWordParams)
  std::string acoustic_model;  // ris enroll's adapted model (empty: pocketsphinx-en-us's)
};

void register_listen(CLI::App& app) {
  auto a = std::make_shared<SessionArgs>();
  a->out = "out/listen";
  a->say_dir = "out/listen/replies";
  a->speak = "auto";
  auto l = std::make_shared<ListenArgs>();
  CLI::App* c = app.add_subcommand("listen", "Speak to the robot: WAV files (one utterance each), a raw PCM stream, or "
                                             "the microphone; it recognizes (PocketSphinx), acts and replies");
  add_session_options(*c, *a);
  c->add_option("wavs", l->wavs, "WAV files, one utterance each, in order");
  c->add_option("--raw", l->raw, "Raw 16-bit little-endian mono PCM, a file or - for stdin, cut into utterances");
  c->add_option("--rate", l->rate, "Sample rate of --raw and of the microphone [Hz]")->capture_default_str();
  c->add_option("--mic", l->mic, "Listen to this ALSA capture device (e.g. default, hw:1)")->expected(0, 1)
      ->default_str("default");
  c->add_option("--seconds", l->seconds, "Stop listening to the microphone after this long [s] (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--garbage", l->garbage, "Reject what is no command: the garbage model's probability per phone "
                                         "(0: none; measured, 0.01 rejects 27 % of commands in 10 dB noise and 0.7 % of clean ones)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_flag("--denoise", l->denoise, "Enhance the speech (a Wiener filter) before recognizing it, for a noisy room");
  c->add_flag("--cross-check", l->cross_check, "Reject what the recognizer does not hear alike through three front ends "
                                               "(as set, enhancement switched, noise removal switched), for a noisy room");
  c->add_option("--background-db", l->background_db, "Reject an utterance whose last word is this many dB below its loudest "
                                                     "(another talker's, a radio's; 0: off; 12 for a noisy room)")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  c->add_option("--acoustic-model", l->acoustic_model, "Hear by this model: ris enroll's, adapted to the person's voice");
  c->add_flag("!--no-new-words", l->new_words, "Hear only known and preset words: no colour, shape, size or material the "
                                              "robot has never heard, proposed, said alone and spelled");
  a->confirm = true;  // a recognizer bound to a grammar always finds its nearest sentence: check before acting
  c->add_flag("!--no-confirm", a->confirm, "Act without repeating each command and waiting for yes or no");
  c->callback([a, l, c] {
    l->use_mic = c->count("--mic") > 0;
    if (l->mic.empty()) l->mic = "default";
    const int sources = int(!l->wavs.empty()) + int(!l->raw.empty()) + int(l->use_mic);
    if (sources != 1) throw InputError("ris listen: give WAV files, --raw or --mic (one of them)");
    if (!language::language_named(a->language).is_english())
      throw InputError(fmt::format("ris listen: speech is English (the acoustic model's language); commands in '{}' are "
                                   "typed with ris shell --language {}", a->language, a->language));
    std::optional<speech::AudioInput> mic;
    if (l->use_mic) mic.emplace(l->mic, l->rate);  // a missing microphone is said before anything else
    const auto session = open_session(*a);
    robot::Session& s = *session;
    dialogue::VoiceParams vp;
    vp.recognizer.garbage_probability = l->garbage;
    vp.recognizer.denoise.enabled = l->denoise;
    vp.recognizer.cross_check = l->cross_check;
    vp.recognizer.background_db = l->background_db;
    if (!l->acoustic_model.empty()) vp.recognizer.model_dir = l->acoustic_model;
    vp.new_words.enabled = l->new_words;
    dialogue::VoiceSession voice(s.machine(), [&s] { return s.store().cloud().words(); }, vp, [&s] {
      std::vector<std::pair<std::string, std::string>> kept;
      for (const auto& p : s.store().pronunciations()) kept.emplace_back(p.word, p.phones);
      return kept;
    });
    // A word learned by voice keeps its pronunciation in the store, beside its teaching.
    voice.on_learned([&s](const dialogue::LearnedWord& l) {
      s.store().set_pronunciation(l.word, l.phones, l.source);
      std::cout << fmt::format("ris listen: learned '{}', heard as {} ({})\n", l.word, l.phones, l.source);
    });
    std::cout << fmt::format("ris listen: the grammar has {} words{}\n", voice.grammar_words().size(),
                             voice.unpronounceable().empty()
                                 ? ""
                                 : fmt::format(" ({} left out, no pronunciation: {})", voice.unpronounceable().size(),
                                               fmt::join(voice.unpronounceable(), ", ")));
    auto utterance = [&](const speech::Audio& audio, const std::string& from) {
      const dialogue::Exchange x = voice.hear(audio);
      const auto& r = x.recognition;
      if (r.status == speech::RecognitionStatus::recognized)
        std::cout << fmt::format("{}: heard '{}' ({:.2f} s of audio, decoded in {:.3f} s)\n", from, r.text, r.audio_seconds,
                                 r.decode_seconds);
      else
        std::cout << fmt::format("{}: {} ({})\n", from, speech::to_string(r.status), r.message);
      reply(s, x.turn);
    };
    for (const auto& w : l->wavs) {
      speech::Audio audio;
      try {
        audio = speech::read_wav(w);
      } catch (const InputError& e) {  // one unreadable file does not end the session
        std::cout << fmt::format("{}: {}\n", w, e.what());
        reply(s, s.rejected("the file could not be read"));
        continue;
      }
      utterance(audio, w);
    }
    if (!l->raw.empty() || l->use_mic) {
      std::ifstream file;
      if (!mic && l->raw != "-") {
        file.open(l->raw, std::ios::binary);
        if (!file) throw InputError(fmt::format("--raw '{}' cannot be read", l->raw));
      }
      const speech::SampleSource source =
          mic ? speech::microphone_source(*mic, l->seconds) : speech::pcm_source(l->raw == "-" ? std::cin : file);
      if (mic) std::cout << "listening... (Ctrl-C ends)\n" << std::flush;
      int count = 0;
      speech::utterances(source, l->rate, [&](const speech::Utterance& u) {
        ++count;
        utterance(u.audio, u.at_end ? fmt::format("utterance {} (at the end)", count)
                                    : fmt::format("utterance {} (ends at {:.1f} s)", count, u.end_s));
      });
      if (count == 0) std::cout << "no speech found in the stream\n";
    }
    if (!a->record.empty()) std::cout << fmt::format("the session's motions: {}\n", s.recording_summary().substr(2));
  });
}

}  // namespace

struct EnrollArgs {
  std::string voice;       // a synthetic person reads the prompts
  std::string recordings;  // or a folder of the person's recordings and their transcription
  std::string mic;         // or the person reads them into this ALSA capture device
  bool use_mic = false;
  int rate = 16000;
  int prompts = 100;
  std::uint64_t seed = 1;
  bool print = false;  // only print the prompts, to record them with any program
  std::string out = "out/enroll/model";
  speech::AdaptationParams adaptation;
};

// A folder of recordings as sphinxtrain keeps them: a transcription file of lines "[<s>] words [</s>] (id)"
// beside id.wav.
std::vector<speech::EnrollmentUtterance> read_recordings(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> lists;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".transcription") lists.push_back(e.path());
  if (lists.size() != 1)
    throw InputError(fmt::format("--recordings '{}' must hold one .transcription file (it holds {})", dir.string(),
                                 lists.size()));
  std::vector<speech::EnrollmentUtterance> out;
  for (const auto& line : speech::read_transcription(lists.front()))
    out.push_back({speech::read_wav(dir / (line.id + ".wav")), line.text});
  return out;
}

void register_enroll(CLI::App& app) {
  auto e = std::make_shared<EnrollArgs>();
  CLI::App* c = app.add_subcommand("enroll", "Adapt the recognizer to a person's voice: they read prompts (or give "
                                             "recordings), and ris writes a model for ris listen --acoustic-model");
  c->add_option("--voice", e->voice, "A synthetic person reads the prompts: an espeak-ng, flite: or festival: voice");
  c->add_option("--recordings", e->recordings, "A folder of the person's WAV files and one .transcription file "
                                               "(lines 'words (id)' for id.wav), e.g. the prompts of --print read aloud");
  c->add_option("--mic", e->mic, "The person reads each prompt into this ALSA capture device")->expected(0, 1)
      ->default_str("default");
  c->add_option("--rate", e->rate, "The microphone's sample rate [Hz]")->capture_default_str();
  c->add_option("--prompts", e->prompts, "How many prompts (100 take two to three minutes to read)")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  c->add_option("--seed", e->seed, "Which prompts")->capture_default_str();
  c->add_flag("--print", e->print, "Print the prompts as a transcription file (words (id)) and stop");
  c->add_option("--method", e->adaptation.method, "map (the whole model; 30 prompts or more) or mllr (one transform)")
      ->check(CLI::IsMember({"map", "mllr"}))->capture_default_str();
  c->add_option("--base", e->adaptation.base_model, "The model adapted")->capture_default_str();
  c->add_option("--out", e->out, "The adapted model's folder")->capture_default_str();
  c->callback([e, c] {
    e->use_mic = c->count("--mic") > 0;
    if (e->mic.empty()) e->mic = "default";
    const std::vector<std::string> prompts =
        speech::enrollment_prompts({e->prompts, e->seed, dialogue::default_vocabulary(), speech::domain_prompt_words(), {}});
    if (e->print) {
      for (std::size_t i = 0; i < prompts.size(); ++i) std::cout << fmt::format("{} (prompt{:04d})\n", prompts[i], i);
      return;
    }
    const int sources = int(!e->voice.empty()) + int(!e->recordings.empty()) + int(e->use_mic);
    if (sources != 1) throw InputError("ris enroll: give --voice, --recordings or --mic (one of them), or --print");
    speech::AdaptationResult r;
    if (!e->voice.empty()) {
      std::cout << fmt::format("ris enroll: {} reads {} prompts\n", e->voice, prompts.size()) << std::flush;
      r = speech::enroll_voices({speech::Voice::parse(e->voice)}, prompts, e->out, e->adaptation);
    } else if (!e->recordings.empty()) {
      r = speech::adapt_acoustic_model(read_recordings(e->recordings), e->out, e->adaptation);
    } else {
      speech::AudioInput mic(e->mic, e->rate);
      std::vector<speech::EnrollmentUtterance> read;
      std::cout << "Read each sentence aloud after it is shown, then pause. (Ctrl-C stops without adapting)\n";
      std::cout << fmt::format("1/{}: {}\n", prompts.size(), prompts[0]) << std::flush;
      const speech::SampleSource from_mic = speech::microphone_source(mic, 0.0);
      const speech::SampleSource source = [&](std::size_t count, std::vector<std::int16_t>& out) {
        if (read.size() < prompts.size()) from_mic(count, out);  // appending nothing ends the stream
      };
      speech::utterances(source, e->rate, [&](const speech::Utterance& u) {
        if (read.size() >= prompts.size()) return;
        read.push_back({u.audio, prompts[read.size()]});
        if (read.size() < prompts.size())
          std::cout << fmt::format("{}/{}: {}\n", read.size() + 1, prompts.size(), prompts[read.size()]) << std::flush;
      });
      r = speech::adapt_acoustic_model(read, e->out, e->adaptation);
    }
    std::cout << fmt::format("ris enroll: {} of {} prompts ({:.0f} s of speech) matched their text; the model adapted "
                             "by {} in {:.1f} s is in {}\n  use it: ris listen --acoustic-model {} ...\n",
                             r.aligned, r.utterances, r.audio_seconds, r.method, r.seconds, r.model_dir.string(),
                             r.model_dir.string());
    for (const auto& t : r.unaligned) std::cout << fmt::format("  not matched (not used): '{}'\n", t);
  });
}

void register_robot_commands(CLI::App& app) {
  register_token_test(app);
  register_shell(app);
  register_listen(app);
  register_enroll(app);
}

}  // namespace ris::app

RIS_CLI_MODULE(ris::app::register_robot_commands)
