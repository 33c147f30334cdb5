// End-to-end tests of ris token-test, ris shell and ris listen.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "support/cli_fixture.h"

namespace {

using ::testing::HasSubstr;
using ris::test::Result;

class RobotCli : public ris::test::Cli {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(RobotCli, TokenTestAsTextWritesItsReportAndStore) {
  // The plumbing, in the ideal world (the realistic world's figure is TokenTest.ByVoice...; the shell's first
  // frame there can take the never-taught small black circle for the small black square).
  const Result r = ris("token-test --world ideal --text --items 3 --no-sweep --out " + path("tt"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("seed 1: contextual 3/3"));
  EXPECT_THAT(r.out, HasSubstr("item  3 'touch a yellow token'"));
  for (const char* f : {"report.md", "scene.png", "training.png", "imagined.png", "knowledge.db"})
    EXPECT_TRUE(std::filesystem::exists(path("tt/") + f)) << f;
  // What it was taught stays in the store: the shell answers from it.
  std::ofstream(path("cmds.txt")) << "touch the small black circle\n# a comment\nput the red circle on the green square\n"
                                     "dance for me\ntouch the purple circle\nthis is a gold disc\n";
  const Result s = ris("shell --world ideal --db " + path("tt/knowledge.db") + " --file " + path("cmds.txt") + " --out " + path("img") +
                       " --record " + path("frames") + " --fps 5");
  ASSERT_EQ(s.code, 0) << s.out;
  EXPECT_THAT(s.out, HasSubstr("the session's motions: "));
  EXPECT_TRUE(std::filesystem::exists(path("frames/frame_00000.png"))) << s.out;
  EXPECT_THAT(s.out, HasSubstr("robot: I touched black_small_disc"));
  EXPECT_THAT(s.out, HasSubstr("robot: I have not been shown what 'on' means"));
  EXPECT_THAT(s.out, HasSubstr("robot: I did not understand 'dance for me'."));
  EXPECT_THAT(s.out, HasSubstr("robot: unknown word 'purple'"));
  EXPECT_THAT(s.out, HasSubstr("robot: I learned: gold disc"));
  const Result bad = ris("token-test --seed 2 --seeds 1-2 --out " + path("tt2"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.out, HasSubstr("--seed or --seeds"));
  EXPECT_EQ(ris("shell --db " + path("k.db") + " --file " + path("none.txt")).code, 1);
}

TEST_F(RobotCli, EnrollAdaptsToRecordingsOfItsPromptsAndListenHearsByTheModel) {
  // The prompts printed as a transcription file (kept as printed), read aloud (here by espeak-ng) into WAV files
  // named by their ids, then enrolled.
  const Result printed = ris("enroll --print --prompts 30 --seed 4");
  ASSERT_EQ(printed.code, 0) << printed.out;
  std::filesystem::create_directories(path("rec"));
  std::ofstream(path("rec/prompts.transcription")) << printed.out;
  std::istringstream lines(printed.out);
  int count = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto open = line.rfind(" (");
    ASSERT_TRUE(open != std::string::npos && line.back() == ')') << "not 'words (id)': " << line;
    const std::string text = line.substr(0, open), id = line.substr(open + 2, line.size() - open - 3);
    ASSERT_EQ(std::system(("espeak-ng -v en-us+f4 -w " + path("rec/" + id + ".wav") + " '" + text + "'").c_str()), 0);
    ++count;
  }
  ASSERT_EQ(count, 30);
  const Result enrolled = ris("enroll --recordings " + path("rec") + " --out " + path("model"));
  ASSERT_EQ(enrolled.code, 0) << enrolled.out;
  EXPECT_THAT(enrolled.out, HasSubstr("of 30 prompts"));
  EXPECT_TRUE(std::filesystem::exists(path("model/adaptation.json")));
  ASSERT_EQ(std::system(("espeak-ng -v en-us+f4 -w " + path("touch.wav") + " 'touch the green square'").c_str()), 0);
  const Result heard = ris("listen --no-confirm --acoustic-model " + path("model") + " --db " + db_ + " " + path("touch.wav"));
  ASSERT_EQ(heard.code, 0) << heard.out;
  EXPECT_THAT(heard.out, HasSubstr("heard 'touch the green square'"));
  // No source, two sources, and a folder without a transcription are refused by name.
  const Result none = ris("enroll");
  EXPECT_EQ(none.code, 1);
  EXPECT_THAT(none.out, HasSubstr("--voice, --recordings or --mic"));
  EXPECT_EQ(ris("enroll --voice en-us --recordings " + path("rec")).code, 1);
  const Result empty = ris("enroll --recordings " + path("model"));
  EXPECT_EQ(empty.code, 1);
  EXPECT_THAT(empty.out, HasSubstr(".transcription"));
}

TEST_F(RobotCli, ListenHearsWavFilesAndARawStream) {
  // A store taught by the shell (the square at the centre of the camera's gaze), then spoken to.
  std::ofstream(path("scene.json"))
      << R"({"tokens": [{"name": "green_large_square", "shape": "square", "size": "large", "colour": "green", "x": 0, "y": 0},
                        {"name": "red_large_disc", "shape": "disc", "size": "large", "colour": "red", "x": 0.15, "y": 0.1}]})";
  std::ofstream(path("teach.txt")) << "this is a green large square\n";
  const Result taught = ris("shell --db " + db_ + " --scene " + path("scene.json") + " --file " + path("teach.txt"));
  ASSERT_EQ(taught.code, 0) << taught.out;
  EXPECT_THAT(taught.out, HasSubstr("robot: I learned: green large square"));
  ASSERT_EQ(std::system(("espeak-ng -v en-us+f2 -w " + path("touch.wav") + " 'touch the green square'").c_str()), 0);
  ASSERT_EQ(std::system(("espeak-ng -v en-us+f2 -w " + path("yes.wav") + " 'yes'").c_str()), 0);
  // It repeats the command and waits for yes (the default when listening), then acts.
  const Result r = ris("listen --db " + db_ + " --scene " + path("scene.json") + " " + path("touch.wav") + " " + path("yes.wav") + " " + path("missing.wav") +
                       " --say-dir " + path("say") + " --out " + path("img"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("heard 'touch the green square'"));
  EXPECT_THAT(r.out, HasSubstr("robot: Did you say: touch the green square?"));
  EXPECT_THAT(r.out, HasSubstr("robot: I touched green_large_square"));
  EXPECT_THAT(r.out, HasSubstr("missing.wav"));
  EXPECT_THAT(r.out, HasSubstr("robot: I could not hear that"));
  EXPECT_TRUE(std::filesystem::exists(path("say/reply_002.wav")));
  const Result direct = ris("listen --no-confirm --db " + db_ + " --scene " + path("scene.json") + " " + path("touch.wav") + " --say-dir " + path("say2"));
  ASSERT_EQ(direct.code, 0) << direct.out;
  EXPECT_THAT(direct.out, HasSubstr("robot: I touched green_large_square"));
  // Silence as a raw stream holds no utterance.
  std::ofstream(path("silence.raw"), std::ios::binary) << std::string(32000, '\0');
  const Result quiet = ris("listen --db " + db_ + " --raw " + path("silence.raw"));
  ASSERT_EQ(quiet.code, 0) << quiet.out;
  EXPECT_THAT(quiet.out, HasSubstr("no speech found"));
  const Result none = ris("listen --db " + db_);
  EXPECT_EQ(none.code, 1);
  EXPECT_THAT(none.out, HasSubstr("one of them"));
}

}  // namespace
