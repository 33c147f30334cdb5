// Enrollment: the acoustic model adapted to one person's voice from prompts they read (issue 17). PocketSphinx's
// model was trained on other voices; a few dozen sentences of the person's own, with their text, move its
// Gaussians to that voice by maximum a posteriori estimation (MAP), or by one linear transform of the means
// (MLLR). The statistics come from sphinxtrain's Baum-Welch (bw), the estimate from its map_adapt or mllr_solve:
// CMU's own trainer for this model, run as programs (Debian's sphinxtrain, sphinxbase-utils and pocketsphinx).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/speech/audio.h"
#include "ris/speech/synthesizer.h"

namespace ris::speech {

struct AdaptationParams {
  /// The model adapted (pocketsphinx-en-us's) and the dictionary the prompts' words are pronounced by.
  std::string base_model = "/usr/share/pocketsphinx/model/en-us/en-us";
  std::string dictionary = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";
  /// "map": every Gaussian's mean and variance and every mixture weight moved towards the person's (a new
  /// model; the better with 30 prompts or more). "mllr": one affine transform of all means (a small file beside
  /// a copy of the base model; for a handful of prompts).
  std::string method = "map";
  /// Where sphinxtrain's programs are (bw, map_adapt, mllr_solve).
  std::string sphinxtrain_dir = "/usr/lib/sphinxtrain";
  /// Fewer prompts than this fraction aligned to their text is an error: the text is not what was said, or the
  /// audio is not speech.
  double min_aligned_fraction = 0.5;
  /// Faint noise before and after each prompt [s], so that its alignment begins and ends in silence.
  double pad_s = 0.25;
  /// Baum-Welch's beams (bw -abeam, -bbeam; its default 1e-100). Wider aligns more prompts of a voice far from the
  /// model's: en-us+m3's 60 prompts, 43 at 1e-100 and 50 at 1e-200 with the padding. When bw aborts at it (an
  /// assertion on some prompts), the adaptation runs again at bw's own 1e-100.
  double beam = 1e-200;
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("base_model", base_model)("dictionary", dictionary)("method", method)("sphinxtrain_dir", sphinxtrain_dir)(
        "min_aligned_fraction", min_aligned_fraction)("pad_s", pad_s)("beam", beam);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static AdaptationParams from_json(const nlohmann::json& j, const std::string& path = "adaptation") {
    return config::from_json<AdaptationParams>(j, path);
  }
};

/// One prompt as the person said it: the audio (any rate the recognizer takes) and the words read.
struct EnrollmentUtterance {
  Audio audio;
  std::string text;
};

struct AdaptationResult {
  std::filesystem::path model_dir;  ///< The adapted model: RecognizerParams::model_dir.
  std::string method;
  int utterances = 0;
  int aligned = 0;  ///< Prompts whose audio Baum-Welch aligned to their text (the others are not used).
  std::vector<std::string> unaligned;  ///< Their texts.
  double audio_seconds = 0.0;
  double seconds = 0.0;  ///< The adaptation's wall time.
  nlohmann::json to_json() const;
};

/// Adapts `params.base_model` to the voice of `utterances` and writes the adapted model to `out_dir` (created;
/// an existing one is replaced only once the new one is complete, so a failure leaves it as it was). The folder
/// is a PocketSphinx model (use it as RecognizerParams::model_dir), with `adaptation.json` saying how it was made;
/// an MLLR adaptation's transform is its `mllr_matrix`, which the Recognizer applies. Throws InputError for no
/// utterances, a prompt's word the dictionary lacks (named), audio the checks refuse, or too few prompts aligned;
/// EnvironmentError naming the package when a program is missing or fails.
AdaptationResult adapt_acoustic_model(const std::vector<EnrollmentUtterance>& utterances,
                                      const std::filesystem::path& out_dir, const AdaptationParams& params = {});

/// A line of a transcription file as sphinxtrain and pocketsphinx-testdata keep them: "[<s>] words [</s>] (id)",
/// the audio in id.wav beside it.
struct Transcribed {
  std::string id;
  std::string text;  ///< The words, lower-cased, without <s> and </s>.
};
/// The lines of `file` (blank ones skipped). Throws InputError naming the file and the line when a line has no
/// (id), or when the file cannot be read or lists nothing.
std::vector<Transcribed> read_transcription(const std::filesystem::path& file);

/// A model folder's MLLR transform (`mllr_matrix`), or empty when it has none.
std::filesystem::path model_mllr(const std::filesystem::path& model_dir);

struct PromptParams {
  int count = 60;
  std::uint64_t seed = 1;
  /// The robot's words, said in commands ("touch the red small circle", "this is a big box").
  std::vector<std::string> words;
  /// Other words read in the prompts for the sounds the robot's words lack (e.g. the domain's words a person may
  /// teach).
  std::vector<std::string> other_words;
  /// Words no prompt says (the ones a test will ask about, so that enrollment never rehearses them).
  std::vector<std::string> avoid;
  /// Sentences no prompt is (a test's own: enrollment reads the robot's words, never the test's sentences).
  std::vector<std::string> avoid_sentences;
  /// The share of descriptions that hold one of `other_words` [0, 1].
  double other_share = 0.25;
};

/// The domain's words (WordNet's colours, shapes, sizes and materials) of three letters or more that the CMU
/// dictionary pronounces: the prompts' other words. Read once per process.
const std::vector<std::string>& domain_prompt_words();

/// The sentences a person reads to enroll: commands of the robot's kinds ("this is a ...", "touch the ... [and
/// the ...]", "imagine a ...", "yes", "no") of one to three of `words` with now and then one of `other_words`.
/// The same for the same seed. Throws InputError for a count outside 1..10000 or no word left to say.
std::vector<std::string> enrollment_prompts(const PromptParams& params);

/// A synthetic person enrolls: `voices`, taken in turn, read `prompts`, and the model is adapted to them (as
/// adapt_acoustic_model). How the experiments enroll the person they simulate.
AdaptationResult enroll_voices(const std::vector<Voice>& voices, const std::vector<std::string>& prompts,
                               const std::filesystem::path& out_dir, const AdaptationParams& params = {});

}  // namespace ris::speech
