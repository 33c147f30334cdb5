// The voice's parameters from and to JSON.
#include "ris/speech/synthesizer.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

TEST(Voice, JsonRoundTripsAndValidates) {
  const Voice v{"en-us+m3", 140, 70};
  const Voice r = Voice::from_json(v.to_json());
  EXPECT_EQ(r.to_json(), v.to_json());
  EXPECT_EQ(r.name, "en-us+m3");
  EXPECT_EQ(r.rate_wpm, 140);
  EXPECT_EQ(r.pitch, 70);
  EXPECT_EQ(Voice::from_json({{"pitch", 30}}).name, Voice{}.name);
  RIS_EXPECT_THROW_MSG(Voice::from_json({{"rate_wpm", "fast"}}), InputError, "voice.rate_wpm", "an integer in",
                       "'fast'");
  RIS_EXPECT_THROW_MSG(Voice::from_json({{"gender", "f"}}), InputError, "voice.gender", "unknown field 'gender'");
  RIS_EXPECT_THROW_MSG(Voice::from_json({{"pitch", 150}}), InputError, "pitch 150");
}

}  // namespace
}  // namespace ris::speech
