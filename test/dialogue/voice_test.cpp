// Speech around the State Machine: the grammar follows the dictionary, bad audio sends it back to the start.
#include "ris/dialogue/voice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::dialogue {
namespace {

using Words = std::vector<std::string>;

class Recorder : public Robot {
 public:
  std::vector<std::string> calls;
  std::set<std::string> taught;
  Outcome teach(const Words& w) override {
    taught.insert(w.begin(), w.end());
    return note("teach", w);
  }
  Outcome touch(const std::vector<Words>& d) override { return note("touch", d.at(0)); }
  Outcome imagine(const Words& w) override { return note("imagine", w); }

 private:
  Outcome note(const std::string& what, const Words& w) {
    std::string s = what;
    for (const auto& x : w) s += " " + x;
    calls.push_back(s);
    return {true, "done: " + s};
  }
};

TEST(Voice, TheGrammarFollowsTheDictionaryAndTheRobotActsOnWhatItHears) {
  Recorder robot;
  StateMachine machine(robot, {.confirm = false});
  Words known;
  VoiceParams p;
  p.vocabulary = {"red", "green", "circle", "square"};
  VoiceSession voice(machine, [&] { return known; }, p);
  EXPECT_EQ(voice.grammar_words(), (Words{"circle", "green", "red", "square"}));
  EXPECT_NE(voice.jsgf().find("<word> = circle | green | red | square;"), std::string::npos) << voice.jsgf();
  const speech::Synthesizer person;
  const speech::Voice v{"en-us+m6", 160, 50};
  Exchange x = voice.hear(person.speak("touch the red circle", v));
  EXPECT_EQ(x.recognition.text, "touch the red circle");
  ASSERT_EQ(robot.calls, (Words{"touch red circle"}));
  EXPECT_TRUE(x.turn.acted);
  EXPECT_GT(x.reply.seconds(), 0.5) << "the reply is spoken";
  // "yellow" is not in the grammar: it cannot be heard until it is a known word (the recognizer forces the
  // nearest sentence it knows, or nothing).
  x = voice.hear(person.speak("touch the yellow square", v));
  EXPECT_EQ(x.recognition.text.find("yellow"), std::string::npos) << x.recognition.text;
  known = {"yellow"};  // taught meanwhile (by text, say)
  x = voice.hear(person.speak("touch the yellow square", v));
  EXPECT_EQ(x.recognition.text, "touch the yellow square");
  EXPECT_EQ(robot.calls.back(), "touch yellow square");
  EXPECT_NE(std::find(voice.grammar_words().begin(), voice.grammar_words().end(), "yellow"), voice.grammar_words().end());
  // A word that cannot be spoken is left out and named, not fatal.
  known = {"yellow", "r2d2"};
  voice.refresh_grammar();
  EXPECT_EQ(voice.grammar_words().size(), 5u);
  EXPECT_EQ(voice.unpronounceable(), (Words{"r2d2"}));
}

TEST(Voice, BadAudioReturnsToTheInitialStateWithAReply) {
  Recorder robot;
  StateMachine machine(robot, {.confirm = true});
  VoiceParams p;
  p.vocabulary = {"red", "circle"};
  VoiceSession voice(machine, {}, p);
  const speech::Synthesizer person;
  Exchange x = voice.hear(person.speak("touch the red circle"));
  ASSERT_EQ(x.turn.state, State::confirming) << x.turn.reply;
  EXPECT_EQ(x.turn.reply, "Did you say: touch the red circle?");
  // Silence instead of yes: back to the start, nothing done.
  x = voice.hear(speech::Audio{16000, std::vector<std::int16_t>(16000, 0)});
  EXPECT_EQ(x.recognition.status, speech::RecognitionStatus::rejected_audio);
  EXPECT_EQ(x.turn.state, State::initial);
  EXPECT_NE(x.turn.reply.find("could not hear"), std::string::npos) << x.turn.reply;
  EXPECT_TRUE(robot.calls.empty());
  // Noise decodes to nothing in the grammar: rejected too.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 3000.0);
  speech::Audio noise{16000, {}};
  for (int i = 0; i < 24000; ++i) noise.samples.push_back(std::int16_t(std::clamp(n(rng), -30000.0, 30000.0)));
  x = voice.hear(noise);
  EXPECT_NE(x.recognition.status, speech::RecognitionStatus::recognized) << x.recognition.text;
  EXPECT_EQ(x.turn.state, State::initial);
  // And the full exchange with "yes".
  voice.hear(person.speak("touch the red circle"));
  x = voice.hear(person.speak("yes"));
  EXPECT_TRUE(x.turn.acted);
  EXPECT_EQ(robot.calls, (Words{"touch red circle"}));
}

TEST(VoiceSession, SpeechThatIsNoCommandIsRejectedByTheGarbageModelAndNothingIsDone) {
  Recorder robot;
  StateMachine machine(robot, {.confirm = true});
  VoiceParams p;
  p.vocabulary = {"red", "green", "circle", "square"};
  p.recognizer.garbage_probability = 0.1;
  VoiceSession voice(machine, {}, p);
  const speech::Synthesizer person;
  Exchange x = voice.hear(person.speak("touch the green square"));
  ASSERT_EQ(x.turn.state, State::confirming) << x.recognition.text;
  // Instead of yes, talk that is no command: rejected, back to the start, said so.
  x = voice.hear(person.speak("the weather is nice today, is it not"));
  EXPECT_TRUE(x.recognition.status == speech::RecognitionStatus::out_of_grammar ||
              x.recognition.status == speech::RecognitionStatus::no_match)
      << speech::to_string(x.recognition.status) << ": " << x.recognition.text;
  EXPECT_EQ(x.turn.state, State::initial);
  EXPECT_NE(x.turn.reply.find("no command I know"), std::string::npos) << x.turn.reply;
  EXPECT_FALSE(x.reply.samples.empty());  // the reply is spoken
  EXPECT_TRUE(robot.calls.empty());
}

TEST(VoiceSession, KeptPronunciationsComeBeforeDerivedOnesAndABadOneIsLeftOut) {
  Recorder robot;
  StateMachine machine(robot, {.confirm = false});
  VoiceParams p;
  p.vocabulary = {"red", "circle"};
  // This is of the known words' pronunciations: the domain's new words, which may be heard for a known word
  // (measured by ris experiment speech), are left out.
  p.new_words.enabled = false;
  // "zorb" and "quux" are in no dictionary; "red" is, and keeps the dictionary's.
  VoiceSession voice(machine, [] { return Words{"zorb", "quux", "red"}; }, p, [] {
    return std::vector<std::pair<std::string, std::string>>{{"zorb", "Z AO R B"}, {"quux", "K QQ K S"}, {"red", "B L UW"}};
  });
  const Words& g = voice.grammar_words();
  EXPECT_NE(std::find(g.begin(), g.end(), "zorb"), g.end());
  EXPECT_NE(std::find(g.begin(), g.end(), "quux"), g.end()) << "its bad phones refused, espeak-ng's derived";
  EXPECT_EQ(voice.pronunciation("zorb"), "Z AO R B");
  EXPECT_NE(voice.pronunciation("quux"), "K QQ K S");
  EXPECT_EQ(voice.pronunciation("red"), "R EH D");
  const Exchange x = voice.hear(speech::Synthesizer().speak("this is the red zorb"));
  EXPECT_EQ(x.recognition.text, "this is the red zorb");
  EXPECT_EQ(robot.calls, (Words{"teach red zorb"}));
}

TEST(VoiceSession, ANewWordIsProposedLearnedOnYesAndHeardAfterwards) {
  Recorder robot;
  StateMachine machine(robot);  // the thesis' confirmation
  VoiceSession voice(machine, [&] { return Words(robot.taught.begin(), robot.taught.end()); });
  std::vector<LearnedWord> kept;
  voice.on_learned([&](const LearnedWord& l) { kept.push_back(l); });
  EXPECT_GT(voice.new_words().size(), 1000u);
  EXPECT_TRUE(std::binary_search(voice.new_words().begin(), voice.new_words().end(), "crimson"));
  EXPECT_FALSE(std::binary_search(voice.new_words().begin(), voice.new_words().end(), "red")) << "in the grammar already";
  EXPECT_FALSE(std::binary_search(voice.new_words().begin(), voice.new_words().end(), "wan")) << "sounds like 'one'";
  const speech::Synthesizer person;
  Exchange x = voice.hear(person.speak("this is a crimson one"));
  ASSERT_EQ(x.stage, NewWordStage::proposing) << x.recognition.text;
  EXPECT_EQ(x.turn.reply, "Did you say: this is a crimson one?");
  EXPECT_EQ(voice.proposed(), (Words{"this", "is", "a", "crimson", "one"}));
  EXPECT_EQ(machine.state(), State::initial) << "the State Machine hears it once the person confirms";
  x = voice.hear(person.speak("yes"));
  EXPECT_EQ(x.stage, NewWordStage::none);
  EXPECT_TRUE(x.turn.acted);
  EXPECT_EQ(robot.calls, (Words{"teach crimson"}));
  ASSERT_EQ(x.learned.size(), 1u);
  EXPECT_EQ(x.learned[0].word, "crimson");
  EXPECT_EQ(x.learned[0].phones, "K R IH M Z AH N");
  EXPECT_EQ(x.learned[0].source, "cmudict");
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].word, "crimson");
  x = voice.hear(person.speak("touch the crimson one"));
  EXPECT_EQ(x.turn.heard.kind, CommandKind::touch) << x.recognition.text;
  EXPECT_EQ(x.turn.heard.descriptions, (std::vector<Words>{{"crimson"}})) << x.recognition.text;
  EXPECT_FALSE(std::binary_search(voice.new_words().begin(), voice.new_words().end(), "crimson")) << "known now";
  // A teaching of known words is proposed the same way (a "no" gives the next best), and taught on yes.
  voice.hear(person.speak("no"));
  x = voice.hear(person.speak("this is a red circle"));
  EXPECT_EQ(x.stage, NewWordStage::proposing);
  EXPECT_EQ(x.turn.reply, "Did you say: this is a red circle?");
  x = voice.hear(person.speak("yes"));
  EXPECT_TRUE(x.turn.acted);
  EXPECT_EQ(robot.calls.back(), "teach red circle");
  EXPECT_TRUE(x.learned.empty()) << "no new word";
}

TEST(VoiceSession, NoGivesTheNextProposalThenSpellingAndGivingUpTeachesNothing) {
  Recorder robot;
  StateMachine machine(robot);
  VoiceParams p;
  p.new_words.proposals = 2;
  p.new_words.repeat_proposals = 0;  // straight to the spelling
  p.new_words.spellings = 1;
  VoiceSession voice(machine, [&] { return Words(robot.taught.begin(), robot.taught.end()); }, p);
  const speech::Synthesizer person;
  // The person says no to each proposal: the robot then asks for the letters.
  Exchange x = voice.hear(person.speak("this is a crimson one"));
  ASSERT_EQ(x.stage, NewWordStage::proposing) << x.recognition.text;
  const Words first = voice.proposed();
  x = voice.hear(person.speak("no"));
  if (x.stage == NewWordStage::proposing) {  // a second proposal, another sentence
    EXPECT_NE(voice.proposed(), first);
    x = voice.hear(person.speak("no"));
  }
  ASSERT_EQ(x.stage, NewWordStage::spelling);
  EXPECT_EQ(x.turn.reply, "Please spell the new word.");
  x = voice.hear(person.speak("C, R, I, M, S, O, N"));
  ASSERT_EQ(x.stage, NewWordStage::confirming) << x.recognition.text;
  EXPECT_NE(x.turn.reply.find("spelled"), std::string::npos) << x.turn.reply;
  // No to the dictionary's word offers the letters as heard, when they differ; no to that gives up (one spelling).
  for (int k = 0; k < 2 && x.stage == NewWordStage::confirming; ++k) x = voice.hear(person.speak("no"));
  EXPECT_EQ(x.stage, NewWordStage::none);
  EXPECT_EQ(machine.state(), State::initial);
  EXPECT_NE(x.turn.reply.find("Please teach it again"), std::string::npos) << x.turn.reply;
  EXPECT_TRUE(robot.calls.empty()) << "nothing taught";
  EXPECT_TRUE(x.learned.empty());
  // The grammar is the commands' again.
  x = voice.hear(person.speak("touch the red circle"));
  EXPECT_EQ(x.recognition.text, "touch the red circle");
}

// One proposal: "no" to it asks for the spelling.
class NewWordDialogue : public ::testing::Test {
 protected:
  static VoiceParams one_proposal() {
    VoiceParams p;
    p.new_words.proposals = 1;
    p.new_words.repeat_proposals = 0;
    return p;
  }
  // "this is a crimson one", proposed, "no": the robot asks for the letters.
  void to_spelling() {
    Exchange x = voice.hear(person.speak("this is a crimson one"));
    ASSERT_EQ(x.stage, NewWordStage::proposing) << x.recognition.text;
    x = voice.hear(person.speak("no"));
    ASSERT_EQ(x.stage, NewWordStage::spelling);
  }
  Recorder robot;
  StateMachine machine{robot};
  VoiceSession voice{machine, [this] { return Words(robot.taught.begin(), robot.taught.end()); }, one_proposal()};
  const speech::Synthesizer person;
};

TEST_F(NewWordDialogue, ASpellingReadBackAndConfirmedTeachesTheSpelledWord) {
  ASSERT_NO_FATAL_FAILURE(to_spelling());
  Exchange x = voice.hear(person.speak("C, R, I, M, S, O, N"));
  ASSERT_EQ(x.stage, NewWordStage::confirming);
  const Words read_back = voice.proposed();
  ASSERT_EQ(read_back.size(), 5u);
  const std::string word = read_back[3];
  EXPECT_EQ(read_back[2], std::string("aeiou").find(word[0]) != std::string::npos ? "an" : "a") << "the article follows";
  EXPECT_EQ(voice.spelling_word(), (std::pair<std::size_t, std::size_t>{0, 1}));
  x = voice.hear(person.speak("yes"));
  EXPECT_EQ(x.stage, NewWordStage::none);
  EXPECT_EQ(robot.calls, (Words{"teach " + word}));
  ASSERT_EQ(x.learned.size(), 1u);
  EXPECT_EQ(x.learned[0].word, word);
  EXPECT_TRUE(x.learned[0].source == "cmudict" || x.learned[0].source == "espeak-ng") << x.learned[0].source;
  EXPECT_EQ(voice.pronunciation(word), x.learned[0].phones);
}

TEST_F(NewWordDialogue, ADialogueCancelledTeachesNothingAndTheCommandsAreHeardAgain) {
  ASSERT_NO_FATAL_FAILURE(to_spelling());
  voice.cancel();
  EXPECT_EQ(voice.stage(), NewWordStage::none);
  EXPECT_TRUE(voice.proposed().empty());
  const Exchange x = voice.hear(person.speak("touch the red circle"));
  EXPECT_EQ(x.recognition.text, "touch the red circle") << "by the commands' grammar, not the letters'";
  EXPECT_TRUE(robot.calls.empty());
}

// A person the shipped model hears well (flite's slt).
struct Person {
  speech::Audio speak(const std::string& text) const { return synthesizer.speak(text, {"flite:slt", 175, 50}); }
  speech::Synthesizer synthesizer;
};

// New words so costly in the teaching that the robot proposes known words for them: the person says no, and is
// asked for the new word alone.
class WordAlone : public ::testing::Test {
 protected:
  static VoiceParams new_words_unlikely() {
    VoiceParams p;
    p.new_words.penalty = 1e-30;
    return p;
  }
  void to_repeating(const std::string& teaching, const Words& meant) {
    Exchange x = voice.hear(person.speak(teaching));
    ASSERT_EQ(x.stage, NewWordStage::proposing) << x.recognition.text;
    ASSERT_NE(voice.proposed(), meant);
    x = voice.hear(person.speak("no"));
    ASSERT_EQ(x.stage, NewWordStage::repeating);
    EXPECT_EQ(x.turn.reply, "Please say the new word alone.");
    EXPECT_EQ(machine.state(), State::initial);
  }
  // The word said alone: the sentence proposed is the one meant, and yes teaches it.
  void alone_and_yes(const std::string& word, const Words& meant, Exchange& x) {
    x = voice.hear(person.speak(word));
    ASSERT_EQ(x.stage, NewWordStage::proposing) << x.recognition.text;
    EXPECT_EQ(voice.proposed(), meant);
    x = voice.hear(person.speak("yes"));
    EXPECT_TRUE(x.turn.acted);
  }
  Recorder robot;
  StateMachine machine{robot};
  VoiceSession voice{machine, [this] { return Words(robot.taught.begin(), robot.taught.end()); }, new_words_unlikely()};
  const Person person{};
};

TEST_F(WordAlone, PicksTheWordAndTheTeachingsAudioTheRest) {
  const Words meant = {"this", "is", "a", "big", "scarlet", "one"};
  ASSERT_NO_FATAL_FAILURE(to_repeating("this is a big scarlet one", meant));
  // The sentence heard again must hold the word said alone, and keeps "big" from the teaching's audio.
  Exchange x;
  ASSERT_NO_FATAL_FAILURE(alone_and_yes("scarlet", meant, x));
  EXPECT_EQ(robot.calls, (Words{"teach big scarlet"}));
  ASSERT_EQ(x.learned.size(), 1u);
  EXPECT_EQ(x.learned[0].word, "scarlet");
  EXPECT_EQ(x.learned[0].source, "cmudict");
}

TEST_F(WordAlone, MayBeOneOfEnglishsFrequentWordsOutsideTheDomain) {
  ASSERT_FALSE(speech::DomainLexicon::wordnet().contains("window"));
  ASSERT_FALSE(std::binary_search(voice.new_words().begin(), voice.new_words().end(), "window")) << "no teaching holds it";
  const Words meant = {"this", "is", "a", "big", "window", "one"};
  ASSERT_NO_FATAL_FAILURE(to_repeating("this is a big window one", meant));
  Exchange x;
  ASSERT_NO_FATAL_FAILURE(alone_and_yes("window", meant, x));
  EXPECT_EQ(robot.calls, (Words{"teach big window"}));
}

TEST_F(WordAlone, UnusableAudioEndsTheDialogueAndTeachesNothing) {
  ASSERT_NO_FATAL_FAILURE(to_repeating("this is a big scarlet one", {"this", "is", "a", "big", "scarlet", "one"}));
  speech::Audio quiet;
  quiet.samples.assign(16000, 0);
  const Exchange x = voice.hear(quiet);
  EXPECT_EQ(x.stage, NewWordStage::none) << x.turn.reply;
  EXPECT_NE(x.turn.reply.find("Please teach it again"), std::string::npos) << x.turn.reply;
  EXPECT_TRUE(robot.calls.empty());
}

TEST(VoiceSession, TheTeachingOffersEnglishsFrequentAdjectivesBesideTheDomain) {
  Recorder robot;
  StateMachine machine(robot);
  const auto& wordnet = speech::DomainLexicon::wordnet();
  ASSERT_FALSE(wordnet.contains("medium")) << "WordNet files it under 'moderate'";
  EXPECT_TRUE(wordnet.adjective("medium"));
  EXPECT_FALSE(wordnet.adjective("window"));
  auto offered = [](const VoiceSession& v, const std::string& w) {
    return std::binary_search(v.new_words().begin(), v.new_words().end(), w);
  };
  VoiceSession with(machine, {});
  EXPECT_TRUE(offered(with, "medium"));
  EXPECT_TRUE(offered(with, "crimson"));
  EXPECT_TRUE(offered(with, "bronze")) << "'browns', a plural, is in no teaching";
  VoiceParams p;
  p.new_words.frequent_adjectives = false;
  VoiceSession without(machine, {}, p);
  EXPECT_FALSE(offered(without, "medium"));
  EXPECT_TRUE(offered(without, "crimson"));
  EXPECT_GT(with.new_words().size(), without.new_words().size());
}

TEST(VoiceSession, AKnownWordHeardForANewOneIsSpelledInItsPlace) {
  Recorder robot;
  StateMachine machine(robot);
  VoiceParams p;
  p.new_words.repeat_proposals = 0;
  VoiceSession voice(machine, [&] { return Words(robot.taught.begin(), robot.taught.end()); }, p);
  const Person person{};
  // Heard as said, all known: the person meant another word, and says no.
  Exchange x = voice.hear(person.speak("this is a red one"));
  ASSERT_EQ(x.stage, NewWordStage::proposing) << x.recognition.text;
  ASSERT_EQ(voice.proposed(), (Words{"this", "is", "a", "red", "one"}));
  x = voice.hear(person.speak("no"));
  ASSERT_EQ(x.stage, NewWordStage::spelling) << x.turn.reply;
  x = voice.hear(person.speak("C, R, I, M, S, O, N"));
  ASSERT_EQ(x.stage, NewWordStage::confirming) << x.recognition.text;
  EXPECT_EQ(voice.proposed(), (Words{"this", "is", "a", "crimson", "one"})) << x.recognition.text;
  x = voice.hear(person.speak("yes"));
  EXPECT_EQ(robot.calls, (Words{"teach crimson"}));
}

TEST(NewWordParams, BadValuesAreNamed) {
  NewWordParams p;
  EXPECT_NO_THROW(p.validate());
  p.proposals = 0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "proposals = 0");
  p = {};
  p.spelling_match = -1;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "spelling_match = -1");
  p = {};
  p.prior.exponent = 2;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "prior_exponent = 2");
  p = {};
  p.repeat_proposals = 11;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "repeat_proposals = 11");
  p = {};
  p.frequent_words = -1;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "frequent_words = -1");
  p = {};
  p.outside_domain = 0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "outside_domain = 0");
  p = {};
  p.word_alternatives = 0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "word_alternatives = 0");
  Recorder robot;
  StateMachine machine(robot);
  VoiceParams vp;
  vp.new_words.spellings = 9;
  RIS_EXPECT_THROW_MSG(VoiceSession(machine, {}, vp), InputError, "spellings = 9");
}

TEST(VoiceParams, JsonRoundTripsWithTheNestedRecognizerAndVoice) {
  VoiceParams p;
  p.recognizer.dither_seed = 4;
  p.recognizer.audio.min_rms = 80.0;
  p.voice = {"en-us", 150, 40};
  p.vocabulary = {"red", "blicket"};
  p.max_description_words = 3;
  p.new_words.proposals = 2;
  p.new_words.prior.exponent = 0.5;
  const VoiceParams q = VoiceParams::from_json(p.to_json());
  EXPECT_EQ(q.new_words.proposals, 2);
  EXPECT_EQ(q.new_words.prior.exponent, 0.5);
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.recognizer.dither_seed, 4);
  EXPECT_EQ(q.recognizer.audio.min_rms, 80.0);
  EXPECT_EQ(q.voice.rate_wpm, 150);
  EXPECT_EQ(q.vocabulary, (Words{"red", "blicket"}));
  EXPECT_EQ(q.max_description_words, 3);
  // Left out, the vocabulary stays the default one; a wrong type and an unknown key name their path, and the
  // voice is validated as it is read.
  EXPECT_EQ(VoiceParams::from_json({{"max_description_words", 2}}).vocabulary, default_vocabulary());
  RIS_EXPECT_THROW_MSG(VoiceParams::from_json({{"vocabulary", {"red", 3}}}), InputError, "voice_session.vocabulary[1]",
                       "a string", "got 3");
  RIS_EXPECT_THROW_MSG(VoiceParams::from_json({{"voice", {{"speed", 1}}}}), InputError, "voice_session.voice.speed",
                       "unknown field 'speed'");
  RIS_EXPECT_THROW_MSG(VoiceParams::from_json({{"voice", {{"rate_wpm", 1000}}}}), InputError, "rate 1000 wpm");
}

}  // namespace
}  // namespace ris::dialogue
