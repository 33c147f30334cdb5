#include "ris/language/grammar.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::language {
namespace {

Lexicon token_lexicon() {
  Lexicon l;
  l.words = {"red", "black", "yellow", "white", "green", "blue", "large", "small", "circle", "square"};
  return l;
}

TEST(Plural, EnglishEndings) {
  EXPECT_EQ(plural_of("square"), "squares");
  EXPECT_EQ(plural_of("box"), "boxes");
  EXPECT_EQ(plural_of("glass"), "glasses");
  EXPECT_EQ(plural_of("berry"), "berries");
  EXPECT_EQ(plural_of("toy"), "toys");
  EXPECT_EQ(plural_of("brush"), "brushes");
}

TEST(Grammar, TheRecognizersGrammarIsTheTemplatesWithTheDictionary) {
  const Grammar g(token_lexicon());
  const std::string jsgf = g.jsgf();
  EXPECT_EQ(jsgf.rfind("#JSGF V1.0;\ngrammar ris;\n", 0), 0u);
  EXPECT_NE(jsgf.find(command_templates()), std::string::npos);
  EXPECT_NE(jsgf.find("<word> = black | blue | circle | green | large | red | small | square | white | yellow;"),
            std::string::npos);
  EXPECT_NE(jsgf.find("<plural_word> = blacks | blues | circles |"), std::string::npos);
  EXPECT_NE(jsgf.find("<relation_1> = on | next to | away from;"), std::string::npos);
  EXPECT_NE(jsgf.find("<relation_2> = between;"), std::string::npos);
  EXPECT_NE(jsgf.find("<description> = <word> [<word> [<word> [<word>]]] [one | token];"), std::string::npos);
  // Every word the grammar uses is in the vocabulary the recognizer must pronounce.
  const auto v = g.vocabulary();
  for (const char* w : {"touch", "put", "instead", "addition", "except", "slowly", "squares", "next", "between", "red"})
    EXPECT_TRUE(std::binary_search(v.begin(), v.end(), std::string(w))) << w;
}

TEST(Grammar, WordsOfOtherScriptsAreParsedButNotSpoken) {
  Lexicon l;
  l.words = {"c\xc3\xadrculo", "verde"};
  const Grammar g(l);
  EXPECT_TRUE(g.parse({"touch", "the", "verde", "c\xc3\xadrculo"}).has_value());
  EXPECT_EQ(g.jsgf().find("c\xc3\xadrculo"), std::string::npos);
  EXPECT_NE(g.jsgf().find("<word> = verde;"), std::string::npos);
  l.words = {"c\xc3\xadrculo"};
  RIS_EXPECT_THROW_MSG(Grammar(l).jsgf(), InputError, "can be spoken");
}

TEST(Grammar, ABadLexiconIsRefusedNamingTheEntry) {
  Lexicon l = token_lexicon();
  l.words.push_back("touch");
  RIS_EXPECT_THROW_MSG(Grammar{l}, InputError, "'touch'", "templates");
  l = token_lexicon();
  l.words.push_back("next");
  RIS_EXPECT_THROW_MSG(Grammar{l}, InputError, "'next'", "relation");
  l = token_lexicon();
  l.words.push_back("two words");
  RIS_EXPECT_THROW_MSG(Grammar{l}, InputError, "'two words'");
  l = token_lexicon();
  l.relations.push_back({"amid", 3});
  RIS_EXPECT_THROW_MSG(Grammar{l}, InputError, "'amid'", "3");
  l = token_lexicon();
  l.relations.clear();
  RIS_EXPECT_THROW_MSG(Grammar{l}, InputError, "relation");
  l = token_lexicon();
  l.words.clear();
  RIS_EXPECT_THROW_MSG(Grammar{l}, InputError, "empty");
  l = token_lexicon();
  l.max_description_words = 0;
  RIS_EXPECT_THROW_MSG(Grammar{l}, InputError, "max_description_words = 0");
}

TEST(Grammar, ParsesIntoNamedRulesAndRefusesWhatTheTemplatesDoNotSay) {
  const Grammar g(token_lexicon());
  const auto t = g.parse({"put", "the", "red", "circle", "between", "the", "yellow", "square", "and", "the", "green", "square"});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->rule, "command");
  const ParseNode* order = t->child("order");
  ASSERT_NE(order, nullptr);
  const ParseNode* put = order->child("clause")->child("put");
  ASSERT_NE(put, nullptr);
  const ParseNode* placement = put->child("put_body")->child("placement");
  ASSERT_NE(placement, nullptr);
  EXPECT_EQ(placement->children_named("reference").size(), 2u);
  EXPECT_EQ(placement->child("relation_2")->words(), (std::vector<std::string>{"between"}));
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"put", "the", "red", "circle", "on"},
                                             {"touch", "the", "purple", "circle"},
                                             {"touch", "the", "red", "circle", "between", "the", "green", "square"},
                                             {"put", "the", "red", "circle", "between", "the", "green", "square"},
                                             {"put", "the", "red", "circle", "on", "a", "green", "square"},
                                             {"touch", "the", "circles", "with", "the", "squares"},
                                             {}}) {
    EXPECT_FALSE(g.parse(bad).has_value()) << ::testing::PrintToString(bad);
  }
}

TEST(Grammar, RelationsOfOneArityOnlyStillMakeAGrammar) {
  Lexicon l = token_lexicon();
  l.relations = {{"between", 2}};
  const Grammar g(l);
  EXPECT_EQ(g.jsgf().find("<relation_1>"), std::string::npos);
  EXPECT_TRUE(g.parse({"put", "the", "red", "circle", "between", "the", "red", "square", "and", "the", "green", "square"}));
  EXPECT_FALSE(g.parse({"put", "the", "red", "circle", "on", "the", "red", "square"}));
}

}  // namespace
}  // namespace ris::language
