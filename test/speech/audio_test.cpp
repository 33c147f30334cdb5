// Audio: WAV files of every PCM and float encoding, resampling, and the audio check (and its parameters).
#include "ris/speech/audio.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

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

// A WAV file of `channels` channels holding `samples` (interleaved, already encoded) in the given format.
std::string wav_bytes(std::uint16_t format, std::uint16_t channels, std::uint16_t bits, const std::string& samples,
                      bool extensible = false, std::uint32_t rate = 16000) {
  std::string out;
  const auto put = [&](std::uint64_t v, int bytes) {
    for (int k = 0; k < bytes; ++k) out.push_back(char((v >> (8 * k)) & 0xFF));
  };
  const std::uint32_t fmt_size = extensible ? 40 : 16;
  out += "RIFF";
  put(4 + 8 + fmt_size + 8 + samples.size(), 4);
  out += "WAVEfmt ";
  put(fmt_size, 4);
  put(extensible ? 0xFFFE : format, 2);
  put(channels, 2);
  put(rate, 4);
  put(std::uint64_t{rate} * channels * bits / 8, 4);
  put(channels * bits / 8, 2);
  put(bits, 2);
  if (extensible) {
    put(22, 2);    // extension size
    put(bits, 2);  // valid bits
    put(0, 4);     // channel mask
    put(format, 2);
    out += std::string("\x00\x00\x00\x00\x10\x00\x80\x00\x00\xAA\x00\x38\x9B\x71", 14);  // the GUID's rest
  }
  out += "data";
  put(samples.size(), 4);
  return out + samples;
}

TEST(Audio, WidePcmAndFloatWavsReadAsSixteenBit) {
  const test::TempDir dir;
  // Full scale, half scale up and down, and zero, in each encoding; read back as 16-bit.
  const std::vector<double> values = {0.0, 0.5, -0.5, -1.0, 0.25};
  const std::vector<std::int16_t> expected = {0, 16384, -16384, -32768, 8192};
  std::string pcm24, pcm32, f32, f64, stereo16;
  for (const double v : values) {
    const std::int32_t i24 = std::int32_t(std::lround(v * 8388608.0)), i32 = std::int32_t(std::lround(v * 2147483647.0));
    for (int k = 0; k < 3; ++k) pcm24.push_back(char((std::uint32_t(i24) >> (8 * k)) & 0xFF));
    for (int k = 0; k < 4; ++k) pcm32.push_back(char((std::uint32_t(i32) >> (8 * k)) & 0xFF));
    const float f = float(v);
    f32.append(reinterpret_cast<const char*>(&f), 4);
    f64.append(reinterpret_cast<const char*>(&v), 8);
  }
  const struct {
    const char* name;
    std::string bytes;
  } files[] = {{"pcm24.wav", wav_bytes(1, 1, 24, pcm24)},
               {"pcm32.wav", wav_bytes(1, 1, 32, pcm32)},
               {"float32.wav", wav_bytes(3, 1, 32, f32)},
               {"float64.wav", wav_bytes(3, 1, 64, f64)},
               {"extensible_float.wav", wav_bytes(3, 1, 32, f32, true)},
               {"extensible_pcm24.wav", wav_bytes(1, 1, 24, pcm24, true)}};
  for (const auto& f : files) {
    test::write_bytes(dir / f.name, f.bytes);
    const Audio a = read_wav(dir / f.name);
    EXPECT_EQ(a.sample_rate, 16000) << f.name;
    EXPECT_EQ(a.samples, expected) << f.name;
  }
  // Beyond full scale a float sample is clamped; NaN is silence.
  // Beyond 2^48 the rounding alone would overflow: clamped first.
  const std::vector<float> loud = {2.0f, -3.0f, std::nanf(""), 1e20f, -1e20f};
  test::write_bytes(dir / "loud.wav", wav_bytes(3, 1, 32, std::string(reinterpret_cast<const char*>(loud.data()), 20)));
  EXPECT_EQ(read_wav(dir / "loud.wav").samples, (std::vector<std::int16_t>{32767, -32768, 0, 32767, -32768}));
  // A sample rate of 0 or one beyond kMaxSampleRate is damage, not audio.
  for (const std::uint32_t rate : {0u, 2000000u, 0x80000000u}) {
    test::write_bytes(dir / "rate.wav", wav_bytes(1, 1, 16, std::string(4, '\0'), false, rate));
    RIS_EXPECT_THROW_MSG(read_wav(dir / "rate.wav"), InputError, "rate.wav", "a sample rate of " + std::to_string(rate));
  }
  Audio bad_rate;
  bad_rate.sample_rate = 1 << 30;
  RIS_EXPECT_THROW_MSG(write_wav(dir / "out.wav", bad_rate), InputError, "out.wav", "a sample rate of 1073741824 Hz");
  // What is not PCM or float is named.
  test::write_bytes(dir / "ulaw.wav", wav_bytes(7, 1, 8, std::string(10, '\x7f')));
  RIS_EXPECT_THROW_MSG(read_wav(dir / "ulaw.wav"), InputError, "ulaw.wav", "format 7 (mu-law) is not supported");
  test::write_bytes(dir / "mp3.wav", wav_bytes(0x55, 1, 16, std::string(10, '\0')));
  RIS_EXPECT_THROW_MSG(read_wav(dir / "mp3.wav"), InputError, "MP3");
  test::write_bytes(dir / "f16.wav", wav_bytes(3, 1, 16, std::string(10, '\0')));
  RIS_EXPECT_THROW_MSG(read_wav(dir / "f16.wav"), InputError, "16-bit float samples; 32 or 64 expected");
  test::write_bytes(dir / "pcm12.wav", wav_bytes(1, 1, 12, std::string(10, '\0')));
  RIS_EXPECT_THROW_MSG(read_wav(dir / "pcm12.wav"), InputError, "12-bit PCM samples; 8, 16, 24 or 32 expected");
}

}  // namespace
}  // namespace ris::speech
