#include "ris/speech/utterances.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

// 16 kHz PCM: faint noise with 300 Hz tone bursts at the given [start, end) seconds.
std::string stream_with_bursts(const std::vector<std::pair<double, double>>& bursts, double seconds) {
  const int rate = 16000;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 30.0);
  std::string bytes;
  for (int i = 0; i < int(seconds * rate); ++i) {
    const double t = double(i) / rate;
    double x = noise(rng);
    for (const auto& [a, b] : bursts)
      if (t >= a && t < b) x += 8000.0 * std::sin(2 * std::numbers::pi * 300.0 * t);
    const auto s = static_cast<std::int16_t>(std::clamp(x, -32768.0, 32767.0));
    bytes.push_back(static_cast<char>(s & 0xff));
    bytes.push_back(static_cast<char>((s >> 8) & 0xff));
  }
  return bytes;
}

TEST(Utterances, AStreamIsCutWhereTheSpeechEnds) {
  std::istringstream in(stream_with_bursts({{1.0, 1.6}, {3.0, 3.8}}, 5.0));
  std::vector<Utterance> found;
  const std::size_t n = utterances(pcm_source(in), 16000, [&](const Utterance& u) { found.push_back(u); });
  ASSERT_EQ(n, 2u);
  ASSERT_EQ(found.size(), 2u);
  // Each ends after its burst plus the trailing silence, and holds the burst and the pre-roll.
  EXPECT_GT(found[0].end_s, 1.6);
  EXPECT_LT(found[0].end_s, 2.6);
  EXPECT_GT(found[1].end_s, 3.8);
  EXPECT_FALSE(found[0].at_end);
  EXPECT_NEAR(found[0].audio.seconds(), 0.6 + 0.2 + 0.5, 0.25);
  EXPECT_EQ(found[0].audio.sample_rate, 16000);
}

TEST(Utterances, SpeechAtTheEndOfTheStreamIsKeptAndSaidSo) {
  std::istringstream in(stream_with_bursts({{0.5, 1.5}}, 1.5) + "x");  // an odd trailing byte is dropped
  std::vector<Utterance> found;
  utterances(pcm_source(in), 16000, [&](const Utterance& u) { found.push_back(u); });
  ASSERT_EQ(found.size(), 1u);
  EXPECT_TRUE(found[0].at_end);
  EXPECT_NEAR(found[0].end_s, 1.5, 1e-9);
}

TEST(Utterances, SilenceHasNoneAndBadParametersAreNamed) {
  std::istringstream quiet(stream_with_bursts({}, 2.0));
  EXPECT_EQ(utterances(pcm_source(quiet), 16000, [](const Utterance&) { FAIL() << "no speech in silence"; }), 0u);
  std::istringstream empty("");
  EXPECT_EQ(utterances(pcm_source(empty), 16000, [](const Utterance&) {}), 0u);
  RIS_EXPECT_THROW_MSG(utterances(pcm_source(empty), 4000, [](const Utterance&) {}), InputError, "4000");
  RIS_EXPECT_THROW_MSG(utterances(pcm_source(empty), 16000, [](const Utterance&) {}, {}, 0.0), InputError, "chunk_s");
}

}  // namespace
}  // namespace ris::speech
