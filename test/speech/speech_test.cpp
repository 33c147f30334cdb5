#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include "ris/core/error.h"
#include "ris/speech/audio.h"
#include "ris/speech/audio_device.h"
#include "ris/speech/endpointer.h"
#include "ris/speech/grammar.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/synthesizer.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

Audio tone(double hz, int rate, double seconds, double amplitude = 8000) {
  Audio a;
  a.sample_rate = rate;
  for (int k = 0; k < int(seconds * rate); ++k)
    a.samples.push_back(std::int16_t(std::clamp(amplitude * std::sin(2 * M_PI * hz * k / rate), -32768.0, 32767.0)));
  return a;
}

int zero_crossings(const Audio& a) {
  int n = 0;
  for (std::size_t k = 1; k < a.samples.size(); ++k) n += (a.samples[k - 1] < 0) != (a.samples[k] < 0);
  return n;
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

// The Shortened Token Test's items 1–23 (thesis 7.5) and teaching phrases, spoken by espeak-ng with two voices at
// two rates, recognized by PocketSphinx with the generated grammar.
std::vector<std::string> token_test_commands() {
  return {"touch a circle", "touch a square", "touch a yellow token", "touch a red one", "touch a green one",
          "touch a black one", "touch a white one", "touch the yellow square", "touch the black circle",
          "touch the green circle", "touch the white square", "touch the small white circle",
          "touch the large yellow square", "touch the large green square", "touch the small black circle",
          "touch the red circle and the green square", "touch the yellow square and the black square",
          "touch the white square and the green circle", "touch the white circle and the red circle",
          "touch the large white circle and the small green square",
          "touch the small black circle and the large yellow square",
          "touch the large green square and the large red square",
          "touch the large white square and the small green circle", "this is a small red circle",
          "this is the large black square", "imagine a small black circle", "yes", "no"};
}

TEST(Speech, TokenTestCommandsAreRecognizedFromSynthesizedSpeech) {
  Recognizer recognizer;
  const std::vector<std::string> dictionary = {"red", "black", "yellow", "white", "green", "small",
                                               "large", "circle", "square", "token", "one"};
  std::vector<std::string> all = dictionary;
  all.insert(all.end(), command_words().begin(), command_words().end());
  recognizer.set_grammar(CommandGrammar{dictionary, 3}.jsgf(), all);
  Synthesizer synth;
  int errors = 0, words = 0;
  double audio = 0, decode = 0;
  for (const Voice& v : evaluation_voices())
    for (const auto& c : token_test_commands()) {
      const Recognition r = recognizer.recognize(synth.speak(c, v));
      const auto ref = words_of(c);
      const int e = word_errors(ref, words_of(r.text));
      if (e) std::cout << v.name << " " << v.rate_wpm << " wpm: '" << c << "' heard as '" << r.text << "' " << r.message << "\n";
      errors += e;
      words += int(ref.size());
      audio += r.audio_seconds;
      decode += r.decode_seconds;
    }
  std::cout << "WER " << 100.0 * errors / words << " % over " << words << " words, real-time factor " << decode / audio << "\n";
  EXPECT_LE(double(errors) / words, 0.02);
}

TEST(Speech, BadAudioIsRejectedWithAReason) {
  Recognizer recognizer;
  recognizer.set_grammar(CommandGrammar{{"red", "circle"}, 2}.jsgf(), {"red", "circle", "this", "is", "a", "the", "touch", "and", "imagine", "yes", "no"});
  Audio silence;
  silence.samples.assign(32000, 0);
  EXPECT_EQ(recognizer.recognize(silence).status, RecognitionStatus::rejected_audio);
  Audio noise;
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 3000);
  for (int k = 0; k < 32000; ++k) noise.samples.push_back(std::int16_t(std::clamp(n(rng), -32000.0, 32000.0)));
  const Recognition heard = recognizer.recognize(noise);
  EXPECT_NE(heard.status, RecognitionStatus::recognized) << "noise heard as '" << heard.text << "'";
  Audio slow = tone(300, 4000, 1.0);
  const Recognition r = recognizer.recognize(slow);
  EXPECT_EQ(r.status, RecognitionStatus::rejected_audio);
  EXPECT_NE(r.message.find("4000 Hz"), std::string::npos) << r.message;
  Synthesizer synth;
  Audio loud = synth.speak("touch the red circle");
  for (auto& s : loud.samples) s = std::int16_t(std::clamp(int(s) * 40, -32768, 32767));
  EXPECT_EQ(recognizer.recognize(loud).status, RecognitionStatus::rejected_audio);
}

TEST(Speech, AWordWithoutAPronunciationIsNamedOrGetsOneFromEspeak) {
  Recognizer recognizer;
  EXPECT_FALSE(recognizer.has_word("blicket"));
  RIS_EXPECT_THROW_MSG(recognizer.set_grammar(CommandGrammar{{"blicket"}}.jsgf(), {"blicket"}), InputError, "blicket");
  const auto phones = Recognizer::pronounce("blicket");
  ASSERT_TRUE(phones.has_value());
  std::cout << "blicket: " << *phones << "\n";
  recognizer.add_word("blicket", *phones);
  EXPECT_TRUE(recognizer.has_word("blicket"));
  std::vector<std::string> all = {"blicket", "red"};
  all.insert(all.end(), command_words().begin(), command_words().end());
  recognizer.set_grammar(CommandGrammar{{"blicket", "red"}, 2}.jsgf(), all);
  const Recognition r = recognizer.recognize(Synthesizer().speak("touch the red blicket"));
  EXPECT_EQ(r.text, "touch the red blicket") << r.message;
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

TEST(SoundCard, AMissingDeviceIsNamed) {
  RIS_EXPECT_THROW_MSG(AudioOutput("ris_no_such_device"), EnvironmentError, "sound card 'ris_no_such_device'");
  RIS_EXPECT_THROW_MSG(AudioInput("ris_no_such_device"), EnvironmentError, "'ris_no_such_device'");
  RIS_EXPECT_THROW_MSG(AudioInput("default", 4000), InputError, "4000 Hz");
}

}  // namespace
}  // namespace ris::speech
