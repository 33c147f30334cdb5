// The command grammar generated from the dictionary, and the word error rate.
#include "ris/speech/grammar.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include "ris/core/error.h"
#include "signals.h"
#include "ris/speech/audio_device.h"
#include "ris/speech/endpointer.h"
#include "ris/speech/synthesizer.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/audio.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

TEST(Grammar, IsGeneratedFromTheDictionaryAndWerCountsEdits) {
  CommandGrammar g{{"red", "circle", "large"}, 3};
  const std::string j = g.jsgf();
  EXPECT_NE(j.find("<word> = circle | large | red;"), std::string::npos) << j;
  EXPECT_NE(j.find("touch <article> <description> [and <article> <description>]"), std::string::npos);
  RIS_EXPECT_THROW_MSG((CommandGrammar{{"Red!"}}.jsgf()), InputError, "'Red!'");
  RIS_EXPECT_THROW_MSG((CommandGrammar{{}}.jsgf()), InputError, "empty");
  EXPECT_EQ(words_of("Touch the RED circle, please."), (std::vector<std::string>{"touch", "the", "red", "circle", "please"}));
  EXPECT_EQ(word_errors({"touch", "the", "red", "circle"}, {"touch", "a", "red", "circle", "now"}), 2);
  EXPECT_DOUBLE_EQ(word_error_rate({"a", "b"}, {"a", "b"}), 0.0);
}

}  // namespace
}  // namespace ris::speech
