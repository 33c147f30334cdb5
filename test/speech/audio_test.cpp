// The audio check's parameters from and to JSON.
#include "ris/speech/audio.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include <cmath>

#include "ris/core/error.h"
#include "signals.h"
#include "ris/speech/audio_device.h"
#include "ris/speech/endpointer.h"
#include "ris/speech/synthesizer.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/grammar.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

TEST(AudioCheckParams, JsonRoundTripsAndChecksAlike) {
  const auto p = test::expect_json_round_trip<AudioCheckParams>({{"min_rms", 50.0}, {"max_clipped_fraction", 0.05},
                                                                 {"min_rate", 11025}, {"max_rate", 44100},
                                                                 {"min_seconds", 0.5}, {"max_seconds", 12.0}});
  const AudioCheckParams q = AudioCheckParams::from_json(p.to_json());
  Audio quiet;
  quiet.sample_rate = 16000;
  for (int k = 0; k < 16000; ++k) quiet.samples.push_back(std::int16_t(80 * std::sin(0.05 * k)));
  EXPECT_EQ(check_audio(quiet, q).status, check_audio(quiet, p).status);
  EXPECT_EQ(check_audio(quiet, q).status, AudioStatus::ok);  // RMS 57 counts as speech at min_rms 50
  EXPECT_EQ(check_audio(quiet).status, AudioStatus::silence);
  RIS_EXPECT_THROW_MSG(AudioCheckParams::from_json({{"min_rate", 8000.5}}), InputError, "audio_check.min_rate",
                       "an integer in", "8000.5");
  RIS_EXPECT_THROW_MSG(AudioCheckParams::from_json({{"max_rms", 1}}), InputError, "audio_check.max_rms",
                       "unknown field 'max_rms'");
}

TEST(Audio, WavRoundTripResamplingAndChecks) {
  const test::TempDir dir;
  const Audio a = tone(440, 22050, 1.0);
  write_wav(dir / "a.wav", a);
  const Audio b = read_wav(dir / "a.wav");
  EXPECT_EQ(b.sample_rate, 22050);
  EXPECT_EQ(b.samples, a.samples);
  const Audio c = resample(a, 16000);
  EXPECT_EQ(c.sample_rate, 16000);
  EXPECT_NEAR(double(c.samples.size()), 16000, 2);
  EXPECT_NEAR(zero_crossings(c), 880, 4) << "the tone keeps its pitch";
  // A tone above the new Nyquist frequency is filtered out, not aliased.
  EXPECT_LT(check_audio(resample(tone(10000, 44100, 1.0), 16000)).rms, 400);
  EXPECT_EQ(check_audio(a).status, AudioStatus::ok);
  EXPECT_EQ(check_audio(tone(440, 16000, 1.0, 20)).status, AudioStatus::silence);
  EXPECT_EQ(check_audio(tone(440, 16000, 1.0, 60000)).status, AudioStatus::clipped);
  EXPECT_EQ(check_audio(tone(440, 4000, 1.0)).status, AudioStatus::wrong_rate);
  EXPECT_EQ(check_audio(tone(440, 16000, 0.05)).status, AudioStatus::too_short);
  std::ofstream(dir / "junk.wav") << "not audio at all";
  RIS_EXPECT_THROW_MSG(read_wav(dir / "junk.wav"), InputError, "junk.wav", "not a WAV");
  RIS_EXPECT_THROW_MSG(read_wav(dir / "missing.wav"), InputError, "missing.wav");
}

}  // namespace
}  // namespace ris::speech
