// New words by voice: a person teaches words the robot never heard, answers its questions, and is heard afterwards.
#include "ris/experiments/new_words.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

TEST(NewWords, EachWordIsTaughtThroughTheDialogueAndHeardInACommandAfterwards) {
  NewWordsParams p;
  p.voices = {{"flite:slt", 175, 50}};
  p.words = {"crimson", "amber", "hexagon"};
  const NewWordsResult r = run_new_words(p);
  ASSERT_EQ(r.voices.size(), 1u);
  const NewWordsVoiceScore& v = r.voices[0];
  ASSERT_EQ(v.words.size(), 3u);
  EXPECT_EQ(v.within(1), 3) << r.to_markdown();
  EXPECT_EQ(v.learned_wrong(), 0);
  for (const auto& w : v.words) {
    EXPECT_TRUE(w.right()) << w.word << " learned as '" << w.learned << "'";
    EXPECT_EQ(w.learned_on_try, 1) << w.word;
    EXPECT_EQ(w.questions, 1) << w.word;
    EXPECT_EQ(w.command, "touch the " + w.word + " one");
    EXPECT_NE(w.command_heard.find(w.word), std::string::npos) << w.command_heard;
    ASSERT_GE(w.dialogue.size(), 4u);
    EXPECT_EQ(w.dialogue[0].rfind("person: this is a", 0), 0u) << w.dialogue[0];
    EXPECT_EQ(w.dialogue[1].rfind("robot: Did you say: this is", 0), 0u) << w.dialogue[1];
    EXPECT_GT(w.teach_audio_seconds, 0.5);
  }
  EXPECT_EQ(v.words[1].dialogue[0], "person: this is an amber one (heard: this is an amber one)") << "an before a vowel";
  EXPECT_LT(v.learned_command_wer(), 0.3);
  EXPECT_GT(v.teach_real_time_factor(), 0.0);
  const auto j = r.to_json();
  EXPECT_EQ(j["voices"][0]["first_try"], 3);
  EXPECT_EQ(j["voices"][0]["taught"].size(), 3u);
  EXPECT_NE(r.to_markdown().find("| flite:slt@175 | 3 | 3 (100.0 %)"), std::string::npos) << r.to_markdown();
  const cv::Mat f = r.figure();
  EXPECT_GT(f.cols, 400);
  EXPECT_GT(f.rows, 60);
}

TEST(NewWords, BadParametersAreNamed) {
  NewWordsParams p;
  p.words = {"crimson", "red"};
  p.voices = {{"flite:slt", 175, 50}};
  RIS_EXPECT_THROW_MSG(run_new_words(p), InputError, "'red' is in the preset vocabulary");
  p.words = {"Crimson"};
  RIS_EXPECT_THROW_MSG(run_new_words(p), InputError, "'Crimson' must be lower-case letters");
  p.words = {};
  RIS_EXPECT_THROW_MSG(run_new_words(p), InputError, "no word to teach");
  p.words = {"crimson"};
  p.max_questions = 0;
  RIS_EXPECT_THROW_MSG(run_new_words(p), InputError, "max_questions = 0");
  EXPECT_EQ(published_new_words().size(), 60u);
}

}  // namespace
}  // namespace ris::experiments
