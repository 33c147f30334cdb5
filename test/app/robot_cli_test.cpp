// End-to-end tests of ris token-test, ris shell and ris listen.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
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
  const Result r = ris("token-test --text --items 3 --no-sweep --out " + path("tt"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("seed 1: contextual 3/3"));
  EXPECT_THAT(r.out, HasSubstr("item  3 'touch a yellow token'"));
  for (const char* f : {"report.md", "scene.png", "training.png", "imagined.png", "knowledge.db"})
    EXPECT_TRUE(std::filesystem::exists(path("tt/") + f)) << f;
  // What it was taught stays in the store: the shell answers from it.
  std::ofstream(path("cmds.txt")) << "touch the small black circle\n# a comment\nput the red circle on the green square\n"
                                     "touch the blue circle\nthis is a gold disc\n";
  const Result s = ris("shell --db " + path("tt/knowledge.db") + " --file " + path("cmds.txt") + " --out " + path("img"));
  ASSERT_EQ(s.code, 0) << s.out;
  EXPECT_THAT(s.out, HasSubstr("robot: I touched black_small_disc"));
  EXPECT_THAT(s.out, HasSubstr("robot: I did not understand 'put the red circle on the green square'."));
  EXPECT_THAT(s.out, HasSubstr("blue"));
  EXPECT_THAT(s.out, HasSubstr("robot: I learned: gold disc"));
  const Result bad = ris("token-test --seed 2 --seeds 1-2 --out " + path("tt2"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.out, HasSubstr("--seed or --seeds"));
  EXPECT_EQ(ris("shell --db " + path("k.db") + " --file " + path("none.txt")).code, 1);
}

TEST_F(RobotCli, ListenHearsWavFilesAndARawStream) {
  // A store taught by the shell, then spoken to.
  std::ofstream(path("teach.txt")) << "this is a green large square\n";
  ASSERT_EQ(ris("shell --db " + db_ + " --scene token-test:1 --file " + path("teach.txt")).code, 0);
  ASSERT_EQ(std::system(("espeak-ng -v en-us+f2 -w " + path("touch.wav") + " 'touch the green square'").c_str()), 0);
  const Result r = ris("listen --db " + db_ + " " + path("touch.wav") + " " + path("missing.wav") + " --say-dir " + path("say"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("heard 'touch the green square'"));
  EXPECT_THAT(r.out, HasSubstr("robot: I touched"));
  EXPECT_THAT(r.out, HasSubstr("missing.wav"));
  EXPECT_THAT(r.out, HasSubstr("I could not hear that"));
  EXPECT_TRUE(std::filesystem::exists(path("say/reply_000.wav")));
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
