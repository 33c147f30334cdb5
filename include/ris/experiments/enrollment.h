// The simulated person enrolls before a test: they read prompts and the acoustic model is adapted to their voice
// (speech/adaptation.h), as a user of ris listen does once with `ris enroll`. Shared by the experiments that hear
// a synthetic person (speech, new words, the Token Test by voice).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/speech/adaptation.h"
#include "ris/speech/synthesizer.h"

namespace ris::experiments {

struct EnrollmentParams {
  int prompts = 0;  ///< Prompts read before the test; 0: no enrollment (the model as shipped).
  /// "commands": the prompts are commands in the robot's words with now and then a word of the domain;
  /// "other": the command frames ("touch the ...") with only the domain's words, never a word of the robot's
  /// vocabulary or of the test's descriptions, nor "yes" or "no" (the stricter check that enrollment does not
  /// rehearse the test).
  std::string words = "commands";
  std::uint64_t seed = 1;
  /// The share of the prompts' descriptions that hold a word of the domain (speech::PromptParams::other_share).
  double other_share = 0.25;
  speech::AdaptationParams adaptation;
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("prompts", prompts)("words", words)("seed", seed)("other_share", other_share)("adaptation", adaptation);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static EnrollmentParams from_json(const nlohmann::json& j, const std::string& path = "enrollment") {
    return config::from_json<EnrollmentParams>(j, path);
  }
};

/// A temporary folder for enrolled models, removed with everything in it when this goes.
class ScratchModels {
 public:
  ScratchModels();
  ~ScratchModels();
  ScratchModels(const ScratchModels&) = delete;
  ScratchModels& operator=(const ScratchModels&) = delete;
  /// A folder in it for the model called `name` (any text: it is made a file name).
  std::filesystem::path operator()(const std::string& name) const;

 private:
  std::filesystem::path dir_;
};

/// `voices` read params.prompts prompts (enrollment_prompts from params.seed and `salt`): made of `robot_words`
/// and the domain's words, never one of `avoid` nor one of `test_sentences` (and for "other", no word of
/// `robot_words` or of `test_sentences`). The adapted model goes to `dir`. Returns the adaptation (no utterances
/// when params.prompts is 0).
speech::AdaptationResult enroll_person(const EnrollmentParams& params, const std::vector<speech::Voice>& voices,
                                       const std::vector<std::string>& robot_words,
                                       const std::vector<std::string>& test_sentences,
                                       const std::vector<std::string>& avoid, const std::filesystem::path& dir,
                                       const std::string& salt);

}  // namespace ris::experiments
