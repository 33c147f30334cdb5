// The error kinds every component throws, and the exit codes the program maps them to.
#include "ris/core/error.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <type_traits>
#include <string>

namespace ris {
namespace {

TEST(CoreError, AnUnknownWordIsBadInputThatNamesTheWord) {
  try {
    throw UnknownWordError("lefft", "unknown word 'lefft'; did you mean 'left'?");
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown word 'lefft'; did you mean 'left'?");
    const auto* unknown = dynamic_cast<const UnknownWordError*>(&e);
    ASSERT_NE(unknown, nullptr);
    EXPECT_EQ(unknown->word(), "lefft");
  }
}

TEST(CoreError, TheKindsAreDistinctSoThatEachGetsItsExitCode) {
  // Input errors are invalid arguments; the store's and the machine's are runtime errors, and not input errors.
  EXPECT_TRUE((std::is_base_of_v<std::invalid_argument, InputError>));
  EXPECT_TRUE((std::is_base_of_v<std::runtime_error, StoreError>));
  EXPECT_TRUE((std::is_base_of_v<std::runtime_error, EnvironmentError>));
  EXPECT_FALSE((std::is_base_of_v<InputError, StoreError>));
  EXPECT_FALSE((std::is_base_of_v<InputError, EnvironmentError>));
  EXPECT_FALSE((std::is_base_of_v<StoreError, EnvironmentError>));
  // The exit codes the README and `ris --help` document.
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitInput, 1);
  EXPECT_EQ(kExitUsage, 2);
  EXPECT_EQ(kExitStore, 3);
  EXPECT_EQ(kExitInternal, 4);
  EXPECT_EQ(kExitEnvironment, 5);
}

}  // namespace
}  // namespace ris
