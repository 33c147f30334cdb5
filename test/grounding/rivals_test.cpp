#include "ris/grounding/rivals.h"

#include <gtest/gtest.h>

#include "support/test_util.h"

namespace ris::grounding {
namespace {

using Words = std::vector<std::string>;

TEST(Rivals, WordsNeverTaughtTogetherThatShareACompanion) {
  SemanticPointCloud cloud;
  // The Token Test's teachings, and two blue tokens: every colour with circle and square, large and small.
  for (const char* colour : {"red", "black", "yellow", "white", "green", "blue"})
    for (const char* size : {"large", "small"})
      for (const char* shape : {"circle", "square"}) cloud.push({colour, size, shape}, test::vec({0.5}));
  cloud.push({"box"}, test::vec({0.1}));  // taught alone: no companion, no rival
  const auto rivals = word_rivals(cloud);
  EXPECT_EQ(rivals.at("circle"), Words{"square"});
  EXPECT_EQ(rivals.at("large"), Words{"small"});
  EXPECT_EQ(rivals.at("red"), (Words{"black", "blue", "green", "white", "yellow"}));
  EXPECT_TRUE(rivals.at("box").empty());
  EXPECT_EQ(rivals.size(), 11u);
}

TEST(Rivals, AWordTaughtWithOnlySomeOthersRivalsTheRest) {
  SemanticPointCloud cloud;
  cloud.push({"red", "circle"}, test::vec({0.1}));
  cloud.push({"green", "circle"}, test::vec({0.2}));
  cloud.push({"red", "square"}, test::vec({0.3}));
  const auto rivals = word_rivals(cloud);
  // red and green share "circle"; square and green share nothing, so green is no rival of square.
  EXPECT_EQ(rivals.at("green"), Words{"red"});
  EXPECT_EQ(rivals.at("square"), Words{"circle"});
  EXPECT_EQ(rivals.at("red"), Words{"green"});
  EXPECT_TRUE(word_rivals(SemanticPointCloud{}).empty());
}

}  // namespace
}  // namespace ris::grounding
