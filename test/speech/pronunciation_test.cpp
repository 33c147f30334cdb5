// Words by their sound: phones, the weighted phone edit distance, and the nearest pronunciations of a CMU-format
// dictionary.
#include "ris/speech/pronunciation.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

TEST(Phones, StressIsDroppedAndAForeignPhoneIsNamed) {
  EXPECT_EQ(split_phones("K R IH1 M Z AH0 N"), (std::vector<std::string>{"K", "R", "IH", "M", "Z", "AH", "N"}));
  EXPECT_EQ(join_phones({"K", "R"}), "K R");
  EXPECT_EQ(model_phones().size(), 39u);
  RIS_EXPECT_THROW_MSG(split_phones("K QX N"), InputError, "'QX'");
}

TEST(Phones, NearPhonesCostLessThanOthers) {
  // "disc" heard as "disk": nothing; as "tisk": a near substitution (D T); as "misk": a whole one.
  EXPECT_EQ(phone_distance({"D", "IH", "S", "K"}, {"D", "IH", "S", "K"}), 0.0);
  EXPECT_EQ(phone_distance({"T", "IH", "S", "K"}, {"D", "IH", "S", "K"}), 0.5);
  EXPECT_EQ(phone_distance({"M", "IH", "S", "K"}, {"D", "IH", "S", "K"}), 1.0);
  EXPECT_EQ(phone_distance({"D", "IH", "S"}, {"D", "IH", "S", "K"}), 1.0);          // one deleted
  EXPECT_EQ(phone_distance({"D", "IH", "S", "K", "S"}, {"D", "IH", "S", "K"}), 1.0);  // one inserted
  EXPECT_EQ(phone_distance({"D", "EH", "S", "K"}, {"D", "IH", "S", "K"}), 0.5);       // two vowels
  RIS_EXPECT_THROW_MSG(phone_distance({"D"}, {"D"}, {.insertion = -1.0}), InputError, "-1");
}

class Dictionary : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() / "ris_pronunciation_test.dict";
    std::ofstream f(path_);
    f << "crimson K R IH1 M Z AH0 N\ncrimsons K R IH1 M Z AH0 N Z\ndisc D IH1 S K\ndisk D IH1 S K\nhuge HH Y UW1 JH\n"
         "huge(2) Y UW1 JH\nteal T IY1 L\nnumber1 N AH1 M B ER0\na.m. EY EH M\nis IH1 Z\n";
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::filesystem::path path_;
};

TEST_F(Dictionary, TheNearestWordsComeFirstEachOnce) {
  const PronouncingDictionary d(path_.string());
  EXPECT_EQ(d.size(), 8u);  // pronunciations; "number1" and "a.m." are not words the grammar can hold
  EXPECT_EQ(d.pronunciations("huge"), (std::vector<std::string>{"HH Y UW JH", "Y UW JH"}));
  EXPECT_TRUE(d.pronunciations("zorb").empty());
  // "crimson" heard with its Z as S and without its N.
  const auto near = d.nearest({"K", "R", "IH", "M", "S", "AH"}, 3);
  ASSERT_EQ(near.size(), 3u);
  EXPECT_EQ(near[0].word, "crimson");
  EXPECT_DOUBLE_EQ(near[0].distance, 1.5);
  EXPECT_EQ(near[1].word, "crimsons");
  // "huge" once, by its nearer variant.
  const auto y = d.nearest({"Y", "UW", "JH"}, 8);
  EXPECT_EQ(y[0].word, "huge");
  EXPECT_EQ(y[0].phones, "Y UW JH");
  EXPECT_EQ(std::count_if(y.begin(), y.end(), [](const WordMatch& m) { return m.word == "huge"; }), 1);
}

TEST_F(Dictionary, WordsWithinAStretchOfSeveral) {
  const PronouncingDictionary d(path_.string());
  // "teal disc" as one stretch of phones: both words match a part of it exactly, before the others.
  const auto in = d.within({"T", "IY", "L", "D", "IH", "S", "K"}, 3, 3);
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in[0].word, "disc");  // the longer first, then the dictionary's order
  EXPECT_EQ(in[1].word, "disk");
  EXPECT_EQ(in[2].word, "teal");
  EXPECT_EQ(in[2].distance, 0.0);
}

TEST_F(Dictionary, BadFilesAndRequestsAreNamed) {
  RIS_EXPECT_THROW_MSG(PronouncingDictionary("/nonexistent/cmu.dict"), InputError, "/nonexistent/cmu.dict");
  std::ofstream(path_) << "zorb Z AO R B\nbouba B UW QQ B AH\n";
  RIS_EXPECT_THROW_MSG(PronouncingDictionary(path_.string()), InputError, "line 2", "'QQ'");
  std::ofstream(path_) << "number1 N AH M\n";
  RIS_EXPECT_THROW_MSG(PronouncingDictionary(path_.string()), InputError, "has no word");
  std::ofstream(path_) << "disc D IH S K\n";
  RIS_EXPECT_THROW_MSG(PronouncingDictionary(path_.string()).nearest({"D"}, 0), InputError, "0 words");
}

TEST(CmuDictionary, TheShippedDictionaryFindsAWordFromItsExactPhones) {
  const PronouncingDictionary& d = PronouncingDictionary::cmu();
  EXPECT_GT(d.size(), 100000u);
  const auto near = d.nearest(split_phones("K R IH M Z AH N"), 5);
  ASSERT_FALSE(near.empty());
  EXPECT_EQ(near[0].word, "crimson");
  EXPECT_EQ(near[0].distance, 0.0);
}

}  // namespace
}  // namespace ris::speech
