#include "ris/experiments/enrollment.h"

#include <unistd.h>

#include <atomic>
#include <set>

#include <fmt/format.h>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/speech/grammar.h"

namespace ris::experiments {

namespace fs = std::filesystem;

void EnrollmentParams::validate() const {
  if (prompts < 0 || prompts > 10000) throw InputError(fmt::format("enrollment: prompts = {} must be in 0..10000", prompts));
  if (words != "commands" && words != "other")
    throw InputError(fmt::format("enrollment: words '{}' must be commands or other", words));
  adaptation.validate();
}

ScratchModels::ScratchModels() {
  static std::atomic<int> counter{0};
  dir_ = fs::temp_directory_path() / fmt::format("ris-enrolled-{}-{}", ::getpid(), counter++);
  fs::create_directories(dir_);
}

ScratchModels::~ScratchModels() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

fs::path ScratchModels::operator()(const std::string& name) const {
  std::string file;
  for (const char c : name) file += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return dir_ / (file.empty() ? "model" : file);
}

speech::AdaptationResult enroll_person(const EnrollmentParams& params, const std::vector<speech::Voice>& voices,
                                       const std::vector<std::string>& robot_words,
                                       const std::vector<std::string>& test_sentences,
                                       const std::vector<std::string>& avoid, const fs::path& dir,
                                       const std::string& salt) {
  params.validate();
  if (params.prompts == 0) return {};
  speech::PromptParams pp;
  pp.count = params.prompts;
  pp.seed = derive_seed(params.seed, "enrollment " + salt);
  pp.avoid = avoid;
  pp.avoid_sentences = test_sentences;
  pp.other_words = speech::domain_prompt_words();
  pp.other_share = params.other_share;
  if (params.words == "commands") {
    pp.words = robot_words;
  } else {
    pp.avoid.insert(pp.avoid.end(), robot_words.begin(), robot_words.end());
    for (const auto& sentence : test_sentences)
      for (const auto& w : speech::words_of(sentence)) pp.avoid.push_back(w);
    // yes and no are the test's too
    pp.avoid.push_back("yes");
    pp.avoid.push_back("no");
  }
  return speech::enroll_voices(voices, speech::enrollment_prompts(pp), dir, params.adaptation);
}

}  // namespace ris::experiments
