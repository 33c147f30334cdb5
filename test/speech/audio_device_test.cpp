// The sound card: a missing device is named.
#include "ris/speech/audio_device.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include "ris/core/error.h"
#include "signals.h"
#include "ris/speech/endpointer.h"
#include "ris/speech/synthesizer.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/grammar.h"
#include "ris/speech/audio.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

TEST(SoundCard, AMissingDeviceIsNamed) {
  RIS_EXPECT_THROW_MSG(AudioOutput("ris_no_such_device"), EnvironmentError, "sound card 'ris_no_such_device'");
  RIS_EXPECT_THROW_MSG(AudioInput("ris_no_such_device"), EnvironmentError, "'ris_no_such_device'");
  RIS_EXPECT_THROW_MSG(AudioInput("default", 4000), InputError, "4000 Hz");
}

}  // namespace
}  // namespace ris::speech
