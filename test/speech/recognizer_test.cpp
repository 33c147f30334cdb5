// The recognizer's parameters from and to JSON (without loading PocketSphinx).
#include "ris/speech/recognizer.h"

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
#include "ris/speech/grammar.h"
#include "ris/speech/audio.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

TEST(RecognizerParams, JsonRoundTripsWithTheNestedAudioCheck) {
  RecognizerParams p;
  p.model_dir = "/opt/models/en-us";
  p.dictionary = "/opt/models/en-us.dict";
  p.audio.min_rms = 60.0;
  p.audio.max_seconds = 20.0;
  p.dither_seed = 9;
  const RecognizerParams q = RecognizerParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.model_dir, "/opt/models/en-us");
  EXPECT_EQ(q.audio.min_rms, 60.0);
  EXPECT_EQ(q.dither_seed, 9);
  // Fields left out keep their defaults, also inside "audio".
  const RecognizerParams r = RecognizerParams::from_json({{"audio", {{"min_seconds", 0.3}}}});
  EXPECT_EQ(r.audio.min_seconds, 0.3);
  EXPECT_EQ(r.audio.max_rate, AudioCheckParams{}.max_rate);
  EXPECT_EQ(r.dictionary, RecognizerParams{}.dictionary);
  RIS_EXPECT_THROW_MSG(RecognizerParams::from_json({{"model_dir", 3}}), InputError, "recognizer.model_dir", "a string",
                       "got 3");
  RIS_EXPECT_THROW_MSG(RecognizerParams::from_json({{"audio", {{"rms", 1}}}}), InputError, "recognizer.audio.rms",
                       "unknown field 'rms'");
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

}  // namespace
}  // namespace ris::speech

namespace ris::speech {
namespace {

std::vector<std::string> grammar_words_with(std::vector<std::string> words) {
  words.insert(words.end(), command_words().begin(), command_words().end());
  return words;
}

TEST(Speech, TheGarbageModelRejectsNoiseAndKeepsCommands) {
  RecognizerParams p;
  p.garbage_probability = 0.1;
  Recognizer recognizer(p);
  recognizer.set_grammar(CommandGrammar{{"red", "green", "circle", "square"}, 2}.jsgf(),
                         grammar_words_with({"red", "green", "circle", "square"}));
  const Recognition said = recognizer.recognize(Synthesizer().speak("touch the red circle"));
  EXPECT_EQ(said.status, RecognitionStatus::recognized) << said.message;
  EXPECT_EQ(said.text, "touch the red circle");
  // Speech that is no command ("the weather is nice today"): the phones fit it better.
  const Recognition other = recognizer.recognize(Synthesizer().speak("the weather is nice today, is it not"));
  EXPECT_EQ(other.status, RecognitionStatus::out_of_grammar) << other.text;
  EXPECT_TRUE(other.text.empty());
  // Without the garbage model the same grammar takes it for some command.
  Recognizer plain;
  plain.set_grammar(CommandGrammar{{"red", "green", "circle", "square"}, 2}.jsgf(),
                    grammar_words_with({"red", "green", "circle", "square"}));
  EXPECT_EQ(plain.recognize(Synthesizer().speak("the weather is nice today, is it not")).status,
            RecognitionStatus::recognized);
  EXPECT_FALSE(Recognizer::garbage_word("garden"));
  EXPECT_TRUE(Recognizer::garbage_word("garbage_aa"));
  // The next best sentences of a command are commands: none goes through the garbage.
  const Recognition best = recognizer.recognize(Synthesizer().speak("touch the green circle"), 5);
  EXPECT_EQ(best.text, "touch the green circle");
  for (const auto& a : best.alternatives) EXPECT_EQ(a.find("garbage_"), std::string::npos) << a;
}

TEST(Speech, AGarbageProbabilityOutOfRangeIsNamed) {
  RIS_EXPECT_THROW_MSG(Recognizer(RecognizerParams{.garbage_probability = -0.1}), InputError, "garbage_probability", "-0.1");
  RIS_EXPECT_THROW_MSG(Recognizer(RecognizerParams{.garbage_probability = 2.0}), InputError, "garbage_probability", "2");
}

TEST(Speech, TheNextBestSentencesAreDistinctAndAWeightShiftsTheChoice) {
  Recognizer recognizer;
  const std::vector<std::string> words = {"red", "green", "circle", "square", "bed"};
  recognizer.set_grammar(CommandGrammar{words, 2}.jsgf(), grammar_words_with(words));
  const Audio audio = Synthesizer().speak("touch the red circle");
  const Recognition r = recognizer.recognize(audio, 3);
  EXPECT_EQ(r.text, "touch the red circle");
  ASSERT_FALSE(r.alternatives.empty());
  for (const auto& a : r.alternatives) {
    EXPECT_NE(a, r.text);
    EXPECT_EQ(a.rfind("touch ", 0), 0u) << a << ": a sentence of the grammar";
  }
  // The same sentences afterwards, from the last utterance's lattice; none once the grammar changes.
  EXPECT_EQ(recognizer.next_best(3), r.alternatives);
  // "red" made a hundred-thousandth as likely: the nearest other word takes its place.
  recognizer.set_grammar(CommandGrammar{words, 2}.jsgf(), grammar_words_with(words), {{"red", 1e-5}});
  EXPECT_TRUE(recognizer.next_best(3).empty()) << "the lattice went with the old grammar";
  const Recognition weighed = recognizer.recognize(audio);
  EXPECT_EQ(weighed.status, RecognitionStatus::recognized);
  EXPECT_EQ(weighed.text.find("red"), std::string::npos) << weighed.text;
  EXPECT_NE(weighed.text.find("circle"), std::string::npos) << weighed.text;
  RIS_EXPECT_THROW_MSG(recognizer.set_grammar(CommandGrammar{words, 2}.jsgf(), grammar_words_with(words), {{"red", 0.0}}),
                       InputError, "'red'");
}

TEST(Speech, TheFirstPublicRuleIsTheOneDecodedBy) {
  Recognizer recognizer;
  // Two public rules: PocketSphinx's own pick is its hash table's order; ris takes the first, by name.
  recognizer.set_grammar("#JSGF V1.0;\ngrammar two;\npublic <first> = touch the red circle;\npublic <second> = yes | no;\n",
                         {"touch", "the", "red", "circle", "yes", "no"});
  const Recognition r = recognizer.recognize(Synthesizer().speak("touch the red circle"));
  EXPECT_EQ(r.text, "touch the red circle");
  const Recognition no = recognizer.recognize(Synthesizer().speak("no"));
  EXPECT_NE(no.text, "no") << "the second rule is not decoded by";
}

TEST(Speech, ManyWordsAreAddedAtOnce) {
  Recognizer recognizer;
  recognizer.add_words({{"zorb", "Z AO R B"}, {"bouba", "B UW B AH"}});
  EXPECT_EQ(recognizer.pronunciation("zorb"), "Z AO R B");
  EXPECT_EQ(recognizer.pronunciation("bouba"), "B UW B AH");
  EXPECT_FALSE(recognizer.pronunciation("blicket").has_value());
  RIS_EXPECT_THROW_MSG(recognizer.add_words({{"blicket", "B L QQ K"}}), InputError, "blicket", "'QQ'");
  // A refused pronunciation adds none of the others.
  RIS_EXPECT_THROW_MSG(recognizer.add_words({{"blorf", "B L AO R F"}, {"zibbet", "Z XX B AH T"}}), InputError, "'XX'");
  EXPECT_FALSE(recognizer.pronunciation("blorf").has_value());
}

}  // namespace
}  // namespace ris::speech

namespace ris::speech {
namespace {

TEST(Speech, TheCrossCheckKeepsCleanCommandsAndRejectsWhatTheFrontEndsHearDifferently) {
  const std::vector<std::string> words = {"red", "green", "yellow", "black", "white", "circle", "square", "small", "large"};
  RecognizerParams checked;
  checked.cross_check = true;
  Recognizer plain, check(checked);
  plain.set_grammar(CommandGrammar{words, 3}.jsgf(), grammar_words_with(words));
  check.set_grammar(CommandGrammar{words, 3}.jsgf(), grammar_words_with(words));
  const Synthesizer voice;
  int plain_wrong = 0, checked_wrong = 0, unsure = 0, clean_right = 0, clean_kept = 0;
  const auto commands = token_test_commands();
  for (std::size_t k = 0; k < 23; ++k) {
    const Audio said = voice.speak(commands[k]);
    // Clean: what the cross-check accepts is what the plain recognizer hears, all three front ends alike.
    const Recognition clean = check.recognize(said), heard = plain.recognize(said);
    ASSERT_EQ(clean.checks.size(), 2u) << commands[k] << ": " << clean.message;
    if (clean.status == RecognitionStatus::recognized) {
      EXPECT_EQ(clean.text, heard.text);
      EXPECT_EQ(clean.checks[0], clean.text);
      EXPECT_EQ(clean.checks[1], clean.text);
    } else {
      EXPECT_EQ(clean.status, RecognitionStatus::unsure);
    }
    clean_right += heard.text == commands[k];
    clean_kept += heard.text == commands[k] && clean.status == RecognitionStatus::recognized;
    // In white noise at 5 dB.
    const Audio noisy = with_white_noise(said, 5.0, unsigned(k + 1));
    const Recognition a = plain.recognize(noisy), b = check.recognize(noisy);
    plain_wrong += a.status == RecognitionStatus::recognized && a.text != commands[k];
    checked_wrong += b.status == RecognitionStatus::recognized && b.text != commands[k];
    if (b.status == RecognitionStatus::unsure) {
      ++unsure;
      EXPECT_TRUE(b.text.empty());
      EXPECT_NE(b.message.find("not sure"), std::string::npos) << b.message;
    }
  }
  std::cout << "clean, 23 commands: " << clean_right << " heard right, " << clean_kept << " of them kept by the cross-check; "
            << "5 dB white noise: wrong accepted " << plain_wrong << " plain, " << checked_wrong << " cross-checked ("
            << unsure << " unsure)\n";
  EXPECT_GE(clean_right, 15);
  EXPECT_GE(clean_kept + 3, clean_right);
  // With the garbage model too: each front end has its own phone words, added once.
  RecognizerParams both = checked;
  both.garbage_probability = 0.1;
  Recognizer garbage_and_check(both);
  garbage_and_check.set_grammar(CommandGrammar{words, 3}.jsgf(), grammar_words_with(words));
  garbage_and_check.set_grammar(CommandGrammar{words, 3}.jsgf(), grammar_words_with(words));
  garbage_and_check.add_word("blicket", "B L IH K AH T");
  EXPECT_EQ(garbage_and_check.recognize(voice.speak("touch the red circle")).text, "touch the red circle");
  EXPECT_TRUE(garbage_and_check.has_word("blicket"));  // few clean commands heard right are lost
  EXPECT_GE(plain_wrong, 3);  // the noise is loud enough that the plain recognizer guesses
  EXPECT_GT(unsure, 0);
  EXPECT_LE(2 * checked_wrong, plain_wrong);
}

TEST(Speech, AQuietWordIsBackgroundSpeechAndRejected) {
  const std::vector<std::string> words = {"red", "green", "circle", "square"};
  RecognizerParams quiet_words;
  quiet_words.background_db = 12.0;
  Recognizer plain, check(quiet_words);
  plain.set_grammar(CommandGrammar{words, 2}.jsgf(), grammar_words_with(words));
  check.set_grammar(CommandGrammar{words, 2}.jsgf(), grammar_words_with(words));
  const Synthesizer voice;
  const Audio command = voice.speak("touch the red circle");
  const Recognition clean = check.recognize(command);
  EXPECT_EQ(clean.status, RecognitionStatus::recognized) << clean.message;
  EXPECT_EQ(clean.text, "touch the red circle");
  ASSERT_EQ(clean.word_levels_db.size(), 4u);
  ASSERT_EQ(clean.word_seconds.size(), 4u);
  for (const double s : clean.word_seconds) EXPECT_GT(s, 0.0);
  EXPECT_EQ(*std::max_element(clean.word_levels_db.begin(), clean.word_levels_db.end()), 0.0);
  EXPECT_GT(*std::min_element(clean.word_levels_db.begin(), clean.word_levels_db.end()), -12.0);
  // Another talker, 25 dB lower, goes on after the command.
  Audio both = command;
  const Audio other = voice.speak("and the green square");
  const double gain = std::pow(10.0, -25.0 / 20.0);
  for (const auto s : other.samples) both.samples.push_back(std::int16_t(std::lround(gain * s)));
  const Recognition heard = plain.recognize(both);
  EXPECT_EQ(heard.text.rfind("touch the red circle and ", 0), 0u) << heard.text;  // the other talker's words too
  const Recognition refused = check.recognize(both);
  EXPECT_EQ(refused.status, RecognitionStatus::unsure) << refused.text;
  EXPECT_TRUE(refused.text.empty());
  EXPECT_NE(refused.message.find("background speech"), std::string::npos) << refused.message;
  RecognizerParams bad;
  bad.background_db = -3.0;
  RIS_EXPECT_THROW_MSG(bad.validate(), InputError, "background_db", "-3");
  bad.background_db = 12.0;
  bad.background_min_seconds = 5.0;
  RIS_EXPECT_THROW_MSG(bad.validate(), InputError, "background_min_seconds", "5");
}

}  // namespace
}  // namespace ris::speech
