// New words by voice (issue 17): a person teaches each word of a published list (colours, shapes, sizes and
// materials, none in the preset vocabulary) by voice, "this is a crimson one", in one session per voice, and
// answers the robot's questions truthfully: yes to the sentence said, no to any other, and the word's letters when
// asked to spell it. Then the person says a command with each word ("touch the crimson one") and the robot's
// grammar, which now holds what it learned, hears it.
//
// A try is one question the robot asks about a word ("Did you say: this is a crimson one?", a proposal or a
// spelling read back): a word learned on the first try was proposed right at once; the third try is the third
// question.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/dialogue/voice.h"
#include "ris/experiments/enrollment.h"
#include "ris/speech/synthesizer.h"

namespace ris::experiments {

/// The 60 published words: 24 colours, 14 shapes, 10 sizes, 12 materials (README, "New words by voice").
const std::vector<std::string>& published_new_words();

struct NewWordsParams {
  std::vector<speech::Voice> voices;  ///< Empty: held_out_voices().
  std::vector<std::string> words = published_new_words();
  dialogue::VoiceParams session;      ///< The robot's hearing and its new-word dialogue.
  int max_questions = 8;              ///< A word's questions before the person gives up [count].
  /// Each voice first enrolls (prompts of the robot's words, never one of `words`) and is heard by its model.
  EnrollmentParams enrollment;
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("voices", voices)("words", words)("session", session)("max_questions", max_questions)("enrollment", enrollment);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
};

/// How one word was taught.
struct WordTeaching {
  std::string word;
  std::string heard;       ///< The first sentence heard.
  std::string learned;     ///< The word the robot learned for it (empty: none).
  int learned_on_try = 0;  ///< The question the person said yes to, 1...; 0 when never.
  int questions = 0;       ///< Questions asked.
  bool repeated = false;   ///< The person was asked to say it alone.
  bool spelled = false;    ///< The person was asked to spell it.
  std::vector<std::string> dialogue;  ///< "person: ... (heard: ...)", "robot: ...", in order.
  double teach_audio_seconds = 0.0, teach_decode_seconds = 0.0;  ///< The first teaching utterance.
  std::string command, command_heard;  ///< "touch the crimson one", afterwards.
  int command_words = 0, command_errors = 0;
  bool right() const { return learned == word; }
};

struct NewWordsVoiceScore {
  speech::Voice voice;
  speech::AdaptationResult enrollment;  ///< How the voice enrolled (no utterances: it did not).
  std::vector<WordTeaching> words;
  int within(int tries) const;  ///< Learned right on try 1..tries.
  int learned_right() const;    ///< Learned right at all.
  int learned_wrong() const;    ///< A word learned that is not the one said.
  double command_wer() const;   ///< The commands' word error rate afterwards.
  double learned_command_wer() const;  ///< The same over the commands with a word learned right.
  double teach_real_time_factor() const;
};

struct NewWordsResult {
  NewWordsParams params;
  std::vector<NewWordsVoiceScore> voices;
  double seconds = 0.0;
  nlohmann::json to_json() const;
  /// A voice a row: first try, within three, learned at all, learned wrong, spelled, the commands' WER (all, and
  /// those of words learned right), the real-time factor of teaching; then what each voice got wrong.
  std::string to_markdown() const;
  /// Per voice: words learned right on the first try, within three, at all (bars), against the 90 % and 98 %
  /// goals.
  cv::Mat figure() const;
};

/// Throws InputError for bad parameters, EnvironmentError when a voice's program or WordNet is missing.
NewWordsResult run_new_words(const NewWordsParams& params, const std::function<void(const std::string&)>& progress = {});

}  // namespace ris::experiments
