// Hearing, measured per voice (issue 17): the Token Test's utterances (the training's "this is a red large
// square" for every token, items 1 to 23, "yes" and "no") said by each voice of a list and recognized by the
// grammar the robot hears by (ris listen's: its default vocabulary and the tokens' words known), word error rate
// and wrong utterances per voice. The voices are other programs' as well as espeak-ng's (flite, festival), so
// that the figure is not one of the voice the recognizer was tuned on.
#pragma once

#include <filesystem>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/dialogue/voice.h"
#include "ris/experiments/enrollment.h"
#include "ris/speech/synthesizer.h"

namespace ris::experiments {

/// espeak-ng's en-us+f2 (the Token Test's own), three other espeak-ng voices, four of flite's and two of
/// festival's, each at its usual rate.
std::vector<speech::Voice> held_out_voices();

struct SpeechEvalParams {
  std::vector<speech::Voice> voices = held_out_voices();
  /// "full" (ris listen's grammar: the default vocabulary, every token word known, four words a description) or
  /// "test" (only the test's words, three a description).
  std::string grammar = "full";
  speech::RecognizerParams recognizer;
  /// The robot's new-word path (ris listen's: on): the domain's words offered to the teaching sentence.
  dialogue::NewWordParams new_words;
  int items = 23;  ///< Items 1..items of the Token Test, 1..36.
  /// Every utterance also said in noise: "white" (Gaussian) and/or "babble" (four other utterances of the same
  /// voice mixed), at each signal-to-noise ratio [dB] (signal and noise power over the whole utterance). And per
  /// noise, `noise_only` clips of the noise alone (1.5 s, at the level of the first ratio), and as many of silence.
  std::vector<std::string> noises;
  std::vector<double> snrs_db = {20.0, 10.0, 5.0};
  int noise_only = 20;
  std::uint64_t seed = 1;  ///< The white noise, the babble's offsets.
  /// The rejection curve: every utterance and clip decoded again with each of these garbage probabilities
  /// (speech::RecognizerParams::garbage_probability), beside the recognizer's own.
  std::vector<double> garbage_sweep;
  /// The rejection curve also with the cross-check (speech::RecognizerParams::cross_check) switched the other way
  /// than the recognizer's, at each garbage probability: both on the same audio.
  bool cross_check_sweep = false;
  /// Each voice first enrolls (reads this many prompts; the model is adapted to it) and is heard by its own model.
  EnrollmentParams enrollment;
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("voices", voices)("grammar", grammar)("recognizer", recognizer)("new_words", new_words)("items", items)("noises", noises)("snrs_db", snrs_db)(
        "noise_only", noise_only)("seed", seed)("garbage_sweep", garbage_sweep)(
        "cross_check_sweep", cross_check_sweep)("enrollment", enrollment);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static SpeechEvalParams from_json(const nlohmann::json& j, const std::string& path = "speech_eval") {
    return config::from_json<SpeechEvalParams>(j, path);
  }
};

/// Utterances said in one condition (clean, or a noise at a ratio), as heard.
struct ConditionScore {
  std::string noise = "clean";
  double snr_db = 0.0;
  int utterances = 0, words = 0;
  int accepted = 0;             ///< Heard as some command (not rejected).
  int accepted_word_errors = 0;  ///< Word errors among the accepted, over their words.
  int accepted_words = 0;
  int wrong = 0;                 ///< Accepted as other words than said: a wrong command.
  double accepted_wer() const { return accepted_words ? double(accepted_word_errors) / accepted_words : 0.0; }
};

struct VoiceScore {
  speech::Voice voice;
  std::vector<ConditionScore> noisy;  ///< Per noise and ratio, in order.
  int utterances = 0, words = 0, word_errors = 0;
  int wrong = 0;     ///< Utterances heard as other words (a wrong command).
  int rejected = 0;  ///< Utterances heard as nothing (no match, or audio refused).
  double audio_seconds = 0.0, decode_seconds = 0.0;
  std::vector<std::pair<std::string, std::string>> misheard;  ///< (said, heard), the first 20.
  speech::AdaptationResult enrollment;  ///< How the voice enrolled (no utterances: it did not).
  double wer() const { return words ? double(word_errors) / words : 0.0; }
  double real_time_factor() const { return audio_seconds > 0 ? decode_seconds / audio_seconds : 0.0; }
};

/// One utterance, or one clip of noise alone, as the recognizer heard it: what the rejection curve is drawn from.
struct HeardSample {
  std::string noise = "clean";  ///< "clean", "white", "babble", or for clips without speech "white alone", "silence"...
  double snr_db = 0.0;
  bool speech = true;      ///< False for noise alone and silence: accepting it is always wrong.
  double garbage_probability = 0.0;  ///< The recognizer's.
  bool cross_check = false;          ///< The recognizer's.
  bool accepted = false;   ///< Heard as a command (not rejected).
  bool right = false;      ///< Accepted as the words said.
  int words = 0, word_errors = 0;
};

/// The trade-off at one garbage probability, with or without the cross-check: what it rejects and what it accepts.
struct RejectionPoint {
  double garbage_probability = 0.0;
  bool cross_check = false;
  double clean_rejected = 0.0;  ///< Clean utterances rejected (false rejects) [fraction].
  double clean_wrong = 0.0;     ///< Clean utterances accepted as other words [fraction].
  double noisy_rejected = 0.0;  ///< In noise at the curve's ratio: rejected, ...
  double noisy_wrong = 0.0;     ///< ... accepted as other words (false accepts) [fraction], ...
  double noisy_accepted_wer = 0.0;  ///< ... and the word error rate of the accepted.
  double alone_rejected = 0.0;  ///< Clips of noise alone and silence rejected [fraction].
};

struct SpeechEvalResult {
  SpeechEvalParams params;
  std::vector<VoiceScore> voices;
  /// Per noise: the clips of noise alone and of silence, and how many of each were rejected (heard as nothing).
  struct NoiseOnly {
    std::string noise;
    int clips = 0, rejected = 0;
  };
  std::vector<NoiseOnly> noise_only;
  std::vector<HeardSample> samples;  ///< Every utterance and clip, as heard.
  double seconds = 0.0;
  /// False rejects against false accepts, a row per garbage probability (lowest first; without the cross-check
  /// first, then with it), with the noisy utterances
  /// at `snr_db`; without it, at curve_snr_db().
  std::vector<RejectionPoint> rejection_curve(double snr_db) const;
  std::vector<RejectionPoint> rejection_curve() const;
  /// The ratio the curve takes its noisy utterances at: 10 dB when measured, else the first measured [dB].
  double curve_snr_db() const;
  nlohmann::json to_json() const;
  /// A table: a voice a row (utterances, WER, wrong, rejected, real-time factor), and what was misheard.
  std::string to_markdown() const;
  /// The rejection curve as a figure: false rejects of clean speech against wrong commands accepted in noise
  /// (at `snr_db`) and noise accepted, one point a garbage probability.
  cv::Mat rejection_figure(double snr_db) const;
  cv::Mat rejection_figure() const;
};

/// Human speech: recordings with a JSGF grammar and transcripts, as pocketsphinx-testdata ships them (`cards/`:
/// NAME.fileids, NAME.gram, NAME.transcription with lines "<s> words </s> (id)", id.wav).
struct RecordedScore {
  std::string corpus;  ///< The folder.
  int utterances = 0, words = 0, word_errors = 0;
  std::vector<std::pair<std::string, std::string>> heard;  ///< (said, heard), every one.
  double wer() const { return words ? double(word_errors) / words : 0.0; }
};

/// The recordings of `dir` (e.g. /usr/share/pocketsphinx/test/data/cards) recognized by their own grammar with
/// ris' recognizer. Throws InputError naming a missing or malformed file.
RecordedScore recognize_recordings(const std::filesystem::path& dir, const speech::RecognizerParams& recognizer = {});

/// Throws InputError for bad parameters, EnvironmentError when a voice's program is missing.
SpeechEvalResult run_speech_eval(const SpeechEvalParams& params,
                                 const std::function<void(const std::string&)>& progress = {});

}  // namespace ris::experiments
