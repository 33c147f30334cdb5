// The new-word path's knowledge: WordNet's domain words, their priors, and spelling.
#include "ris/speech/new_words.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "ris/core/error.h"
#include "ris/speech/pronunciation.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

bool has(const std::vector<Domain>& ds, Domain d) { return std::find(ds.begin(), ds.end(), d) != ds.end(); }

TEST(DomainLexicon, WordNetGivesColoursShapesSizesAndMaterialsAndNoOtherWords) {
  const DomainLexicon& l = DomainLexicon::wordnet();
  EXPECT_GT(l.words().size(), 2000u);
  EXPECT_LT(l.words().size(), 10000u);
  EXPECT_TRUE(std::is_sorted(l.words().begin(), l.words().end()));
  EXPECT_TRUE(has(l.domains("crimson"), Domain::colour));
  EXPECT_TRUE(has(l.domains("hexagon"), Domain::shape));
  EXPECT_TRUE(has(l.domains("huge"), Domain::size));
  EXPECT_TRUE(has(l.domains("tiny"), Domain::size));
  EXPECT_TRUE(has(l.domains("wooden"), Domain::material));
  EXPECT_TRUE(has(l.domains("velvet"), Domain::material));
  EXPECT_TRUE(has(l.domains("copper"), Domain::colour) && has(l.domains("copper"), Domain::material)) << "in two";
  for (const char* other : {"because", "run", "quickly", "democracy", "yesterday", "color", "colour", "material", "solid"})
    EXPECT_FALSE(l.contains(other)) << other;
  for (const auto& w : l.words()) ASSERT_TRUE(std::all_of(w.begin(), w.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '\''; })) << w;
}

TEST(DomainLexicon, AMissingOrMalformedDatabaseIsNamed) {
  RIS_EXPECT_THROW_MSG(DomainLexicon("/nonexistent/wordnet"), EnvironmentError, "/nonexistent/wordnet/data.noun",
                       "wordnet-base");
  const auto dir = std::filesystem::temp_directory_path() / "ris_wordnet_bad";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "data.noun") << "  licence header\n00001740 03 n 01 entity 0 | gloss\n";
  std::ofstream(dir / "data.adj") << "";
  RIS_EXPECT_THROW_MSG(DomainLexicon(dir.string()), InputError, "line 2", "data.noun", "pointer count");
  std::ofstream(dir / "data.noun") << "00001740 03 n zz entity 0 000 | gloss\n";
  RIS_EXPECT_THROW_MSG(DomainLexicon(dir.string()), InputError, "line 1", "word count 'zz'");
  std::ofstream(dir / "data.noun") << "00001740 03 n 01 entity 0 000 | that which exists\n";
  RIS_EXPECT_THROW_MSG(DomainLexicon(dir.string()), InputError, "no colour, shape, size or material");
  std::filesystem::remove_all(dir);
}

TEST(WordPriors, FrequentWordsWeighMoreAndTheExponentFlattensThem) {
  const auto p = word_priors({"silver", "octagon", "notawordatall"});
  EXPECT_GT(p.at("silver"), p.at("octagon"));
  EXPECT_GE(p.at("octagon"), p.at("notawordatall")) << "a word the model lacks gets its smallest";
  for (const auto& [w, v] : p) EXPECT_TRUE(v > 0.0 && v <= 1.0) << w;
  const auto flat = word_priors({"silver", "octagon"}, {.exponent = 0.0});
  EXPECT_DOUBLE_EQ(flat.at("silver"), 1.0);
  EXPECT_DOUBLE_EQ(flat.at("octagon"), 1.0);
  RIS_EXPECT_THROW_MSG(word_priors({"silver"}, {.exponent = 1.5}), InputError, "exponent = 1.5");
  RIS_EXPECT_THROW_MSG(word_priors({}), InputError, "no words");
  RIS_EXPECT_THROW_MSG(word_priors({"silver"}, {.language_model = "/nonexistent.lm.bin"}), EnvironmentError,
                       "/nonexistent.lm.bin");
}

TEST(FrequentWords, AreTheLanguageModelsMostProbableWordsOfLetters) {
  const auto w = frequent_words(5000);
  ASSERT_EQ(w.size(), 5000u);
  EXPECT_EQ(w.front(), "the");
  EXPECT_NE(std::find(w.begin(), w.end(), "medium"), w.end());
  for (const auto& x : w) EXPECT_TRUE(std::all_of(x.begin(), x.end(), [](char c) { return c >= 'a' && c <= 'z'; })) << x;
  EXPECT_EQ(std::set<std::string>(w.begin(), w.end()).size(), w.size()) << "each once";
  const auto few = frequent_words(10);
  EXPECT_TRUE(std::equal(few.begin(), few.end(), w.begin())) << "most probable first";
  RIS_EXPECT_THROW_MSG(frequent_words(0), InputError, "count = 0");
  RIS_EXPECT_THROW_MSG(frequent_words(5, "/nonexistent.lm.bin"), EnvironmentError, "/nonexistent.lm.bin");
}

TEST(Spelling, TheGrammarsLettersAreTheNamesAndTheWordIsTheirLetters) {
  ASSERT_EQ(letter_words().size(), 26u);
  ASSERT_EQ(letter_pronunciations().size(), 26u);
  EXPECT_EQ(letter_pronunciations()[0], (std::pair<std::string, std::string>{"letter_a", "EY"}));
  for (const auto& [w, phones] : letter_pronunciations()) EXPECT_NO_THROW(split_phones(phones)) << w;
  EXPECT_EQ(spelled_word("letter_c letter_r letter_i letter_m"), "crim");
  EXPECT_EQ(spelled_word("letter_d yes letter_x"), "dx") << "words that are no letter skipped";
  EXPECT_EQ(spelled_word(""), "");
  EXPECT_EQ(spoken_letters("disc"), "D, I, S, C");
  EXPECT_EQ(spoken_letters("don't"), "D, O, N, T") << "letters only";
  const std::string g = spelling_jsgf(3);
  EXPECT_NE(g.find("public <spelling> = <letter> [<letter> [<letter>]];"), std::string::npos) << g;
  EXPECT_NE(g.find("letter_z;"), std::string::npos) << g;
  RIS_EXPECT_THROW_MSG(spelling_jsgf(0), InputError, "max_letters = 0");
}

TEST(Spelling, RhymingLettersAndEchoesCostLessAndTheNearestWordIsFound) {
  EXPECT_DOUBLE_EQ(spelling_distance("disc", "disc"), 0.0);
  EXPECT_DOUBLE_EQ(spelling_distance("mn", "mm"), 0.4) << "m and n rhyme";
  EXPECT_DOUBLE_EQ(spelling_distance("dx", "dm"), 1.0);
  EXPECT_DOUBLE_EQ(spelling_distance("dei", "di"), 0.3) << "the e of d's name heard again";
  EXPECT_DOUBLE_EQ(spelling_distance("dai", "di"), 1.0) << "an a after d is no echo";
  EXPECT_DOUBLE_EQ(spelling_distance("", "abc"), 3.0);
  EXPECT_DOUBLE_EQ(spelling_distance("abc", ""), 3.0);
  const std::vector<std::string> words = {"crimson", "disc", "dish", "medium", "median"};
  EXPECT_EQ(nearest_spelling("deisc", words).word, "disc");
  EXPECT_EQ(nearest_spelling("nedium", words).word, "medium");
  EXPECT_DOUBLE_EQ(nearest_spelling("nedium", words).distance, 0.4);
  EXPECT_EQ(nearest_spelling("anything", {}).word, "");
}

}  // namespace
}  // namespace ris::speech
