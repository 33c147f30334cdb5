// The endpointer's parameters from and to JSON.
#include "ris/speech/endpointer.h"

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
#include "ris/speech/synthesizer.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/grammar.h"
#include "ris/speech/audio.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

TEST(EndpointParams, JsonRoundTripsAndCutsAlike) {
  const auto p = test::expect_json_round_trip<EndpointParams>(
      {{"frame_s", 0.01}, {"speech_above_floor_db", 10.0}, {"min_level_dbfs", -45.0}, {"min_speech_s", 0.1},
       {"trailing_silence_s", 0.3}, {"pre_roll_s", 0.1}, {"max_utterance_s", 0.5}});
  const EndpointParams q = EndpointParams::from_json(p.to_json());
  // Silence, a 1.2 s tone, silence: both endpointers cut it into the same pieces.
  std::vector<std::int16_t> stream(8000, 0);
  for (int k = 0; k < 19200; ++k) stream.push_back(std::int16_t(8000 * std::sin(2 * M_PI * 300 * k / 16000.0)));
  stream.resize(stream.size() + 16000, 0);
  Endpointer a(16000, p), b(16000, q);
  const auto pa = a.feed(stream.data(), stream.size()), pb = b.feed(stream.data(), stream.size());
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_GE(pa.size(), 2u);
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i].samples, pb[i].samples);
  RIS_EXPECT_THROW_MSG(EndpointParams::from_json({{"frame_s", "20ms"}}), InputError, "endpoint.frame_s", "a number",
                       "'20ms'");
  RIS_EXPECT_THROW_MSG(EndpointParams::from_json({{"hangover_s", 0.2}}), InputError, "endpoint.hangover_s",
                       "unknown field 'hangover_s'");
  RIS_EXPECT_THROW_MSG(EndpointParams::from_json({{"frame_s", 1.0}}), InputError, "frame_s = 1");
}

// A stream: quiet noise, a command, a pause, "yes", a click, and quiet again.
TEST(Endpointing, CutsAStreamIntoItsUtterances) {
  const Synthesizer synth;
  const Audio command = resample(synth.speak("touch the red circle"), 16000), yes = resample(synth.speak("yes"), 16000);
  std::mt19937 rng(2);
  std::normal_distribution<double> hiss(0.0, 20.0);
  std::vector<std::int16_t> stream;
  auto quiet = [&](double s) {
    for (int i = 0; i < int(s * 16000); ++i) stream.push_back(std::int16_t(hiss(rng)));
  };
  quiet(0.6);
  stream.insert(stream.end(), command.samples.begin(), command.samples.end());
  quiet(1.0);
  stream.insert(stream.end(), yes.samples.begin(), yes.samples.end());
  quiet(1.0);
  for (int i = 0; i < 480; ++i) stream.push_back(std::int16_t(i % 2 ? 20000 : -20000));  // a 30 ms click
  quiet(1.0);
  Endpointer e(16000);
  std::vector<Audio> found;
  for (std::size_t at = 0; at < stream.size(); at += 1000) {
    auto u = e.feed(stream.data() + at, std::min<std::size_t>(1000, stream.size() - at));
    found.insert(found.end(), u.begin(), u.end());
  }
  if (auto last = e.finish()) found.push_back(*last);
  ASSERT_EQ(found.size(), 2u) << "the click is too short to be speech";
  EXPECT_NEAR(found[0].seconds(), command.seconds(), 0.8);
  EXPECT_GT(found[0].seconds(), command.seconds() - 0.3);
  Recognizer recognizer;
  std::vector<std::string> all = {"red", "circle"};
  all.insert(all.end(), command_words().begin(), command_words().end());
  recognizer.set_grammar(CommandGrammar{{"red", "circle"}, 2}.jsgf(), all);
  EXPECT_EQ(recognizer.recognize(found[0]).text, "touch the red circle");
  EXPECT_EQ(recognizer.recognize(found[1]).text, "yes");
  // Digital silence first (the floor is held at -90 dBFS), then hiss, then the command: one utterance.
  Endpointer silent_start(16000);
  std::vector<std::int16_t> zeros(16000, 0);
  EXPECT_TRUE(silent_start.feed(zeros.data(), zeros.size()).empty());
  EXPECT_GE(silent_start.noise_floor_dbfs(), -90.0);
  const std::size_t hiss_and_command = std::size_t(0.6 * 16000) + command.samples.size() + 16000;
  const auto after = silent_start.feed(stream.data(), hiss_and_command);
  EXPECT_EQ(after.size(), 1u);
  // An utterance still going at the end of the stream comes out of finish(); a long one is cut.
  Endpointer open(16000);
  EXPECT_TRUE(open.feed(command.samples.data(), command.samples.size() / 2).empty());
  ASSERT_TRUE(open.finish());
  EndpointParams p;
  p.max_utterance_s = 0.5;
  Endpointer cut(16000, p);
  const auto pieces = cut.feed(command.samples.data(), command.samples.size());
  EXPECT_GE(pieces.size(), 2u) << "a 1.5 s command in pieces of at most 0.5 s";
  for (const auto& piece : pieces) EXPECT_LE(piece.seconds(), 0.5 + 1e-9);
  p = {};
  p.frame_s = 1.0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "frame_s");
  RIS_EXPECT_THROW_MSG(Endpointer(4000), InputError, "4000 Hz");
}

}  // namespace
}  // namespace ris::speech
