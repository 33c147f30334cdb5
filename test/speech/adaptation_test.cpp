// Enrollment: prompts, the adapted model (MAP and MLLR through sphinxtrain) and what it refuses.
#include "ris/speech/adaptation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "ris/core/error.h"
#include "ris/speech/grammar.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/synthesizer.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

const std::vector<std::string> kWords = {"red", "green", "blue", "white", "black", "yellow", "small", "large",
                                         "circle", "square", "token", "one"};

TEST(EnrollmentPrompts, AreTheSameForASeedAndSayOnlyTheirWords) {
  PromptParams p{40, 7, kWords, {"crimson", "granite"}, {"blue"}};
  const auto a = enrollment_prompts(p), b = enrollment_prompts(p);
  ASSERT_EQ(a.size(), 40u);
  EXPECT_EQ(a, b);
  p.seed = 8;
  EXPECT_NE(enrollment_prompts(p), a);
  std::set<std::string> allowed(kWords.begin(), kWords.end());
  allowed.insert({"crimson", "granite", "this", "is", "a", "an", "the", "touch", "and", "imagine", "yes", "no"});
  bool other = false;
  for (const auto& prompt : a)
    for (const auto& w : words_of(prompt)) {
      EXPECT_TRUE(allowed.count(w)) << "'" << w << "' in '" << prompt << "'";
      EXPECT_NE(w, "blue") << "an avoided word in '" << prompt << "'";
      other = other || w == "crimson" || w == "granite";
    }
  EXPECT_TRUE(other) << "no prompt holds one of the other words";
  // With yes and no avoided, no prompt is an answer (without, some are).
  EXPECT_TRUE(std::find(a.begin(), a.end(), "yes") != a.end() || std::find(a.begin(), a.end(), "no") != a.end());
  p.avoid = {"yes", "no"};
  for (const auto& prompt : enrollment_prompts(p)) EXPECT_TRUE(prompt != "yes" && prompt != "no");
}

TEST(EnrollmentPrompts, RefuseABadCountAndNoWords) {
  RIS_EXPECT_THROW_MSG(enrollment_prompts({0, 1, kWords, {}, {}}), InputError, "count = 0");
  RIS_EXPECT_THROW_MSG(enrollment_prompts({5, 1, {"red"}, {}, {"red"}}), InputError, "no word");
}

TEST(ReadTranscription, TakesTheWordsAndIdsWithoutTheSentenceMarks) {
  test::TempDir dir;
  test::write_bytes(dir / "t.transcription", "<s> Eight of Spades </s> (an4_1)\n\ntouch the red one (p0001)\n");
  const auto lines = read_transcription(dir / "t.transcription");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].id, "an4_1");
  EXPECT_EQ(lines[0].text, "eight of spades");
  EXPECT_EQ(lines[1].id, "p0001");
  EXPECT_EQ(lines[1].text, "touch the red one");
  test::write_bytes(dir / "bad.transcription", "touch the red one\n");
  RIS_EXPECT_THROW_MSG(read_transcription(dir / "bad.transcription"), InputError, "bad.transcription:1", "(id)");
  test::write_bytes(dir / "empty.transcription", "\n");
  RIS_EXPECT_THROW_MSG(read_transcription(dir / "empty.transcription"), InputError, "lists no recording");
  RIS_EXPECT_THROW_MSG(read_transcription(dir / "none.transcription"), InputError, "cannot read");
}

TEST(AdaptationParams, RefuseBadValuesByName) {
  AdaptationParams p;
  p.method = "fmllr";
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "fmllr");
  p = {};
  p.min_aligned_fraction = 1.5;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "min_aligned_fraction");
  p = {};
  p.beam = 0.0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "beam");
  p = {};
  p.method = "mllr";
  EXPECT_EQ(AdaptationParams::from_json(p.to_json()).to_json(), p.to_json());
}

// Prompts of `voice`, said by the synthesizer.
std::vector<EnrollmentUtterance> read_by(const Voice& voice, int count, std::uint64_t seed) {
  const Synthesizer synthesizer;
  std::vector<EnrollmentUtterance> out;
  for (const auto& text : enrollment_prompts({count, seed, kWords, {}, {}}))
    out.push_back({synthesizer.speak(text, voice), text});
  return out;
}

TEST(AdaptAcousticModel, RefusesWhatItCannotUseAndKeepsTheOldModel) {
  test::TempDir dir;
  RIS_EXPECT_THROW_MSG(adapt_acoustic_model({}, dir / "m"), InputError, "no prompt");
  auto prompts = read_by(Voice{"en-us+f4"}, 2, 3);
  prompts[1].text = "touch the zorblax";
  RIS_EXPECT_THROW_MSG(adapt_acoustic_model(prompts, dir / "m"), InputError, "zorblax", "prompt 2");
  prompts = read_by(Voice{"en-us+f4"}, 2, 3);
  prompts[0].audio.samples.assign(16000, 0);
  RIS_EXPECT_THROW_MSG(adapt_acoustic_model(prompts, dir / "m"), InputError, "prompt 1");
  AdaptationParams missing;
  missing.sphinxtrain_dir = (dir / "nowhere").string();
  RIS_EXPECT_THROW_MSG(adapt_acoustic_model(read_by(Voice{"en-us+f4"}, 2, 3), dir / "m", missing), EnvironmentError,
                       "sphinxtrain");
  // Texts that are not what was said: the audio of short answers under long sentences does not align.
  std::filesystem::create_directories(dir / "m");
  test::write_bytes(dir / "m" / "kept", "the old model");
  test::write_bytes(dir / "m" / "adaptation.json", "{}");
  std::vector<EnrollmentUtterance> wrong;
  const Synthesizer synthesizer;
  for (int i = 0; i < 4; ++i)
    wrong.push_back({synthesizer.speak("yes", Voice{"en-us+f4"}),
                     "touch the large yellow square and the small white circle and the black token"});
  RIS_EXPECT_THROW_MSG(adapt_acoustic_model(wrong, dir / "m"), InputError, "0 of 4 prompts matched");
  EXPECT_EQ(test::read_bytes(dir / "m" / "kept"), "the old model");
  // Nothing of the attempts is left beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
  // A folder that is not an adapted model is never replaced.
  std::filesystem::create_directories(dir / "documents");
  test::write_bytes(dir / "documents" / "letter.txt", "dear");
  RIS_EXPECT_THROW_MSG(adapt_acoustic_model(read_by(Voice{"en-us+f4"}, 2, 3), dir / "documents/"), InputError,
                       "documents", "not an adapted model");
  EXPECT_EQ(test::read_bytes(dir / "documents" / "letter.txt"), "dear");
}

TEST(EnrollmentPrompts, NeverATestsOwnSentence) {
  PromptParams p{200, 2, {"red", "circle"}, {}, {}};
  const auto free = enrollment_prompts(p);
  p.avoid_sentences = {"touch the red circle", "yes", "no", "this is a red circle"};
  const auto kept = enrollment_prompts(p);
  ASSERT_EQ(kept.size(), 200u);
  EXPECT_NE(std::find(free.begin(), free.end(), "touch the red circle"), free.end()) << "the check would be empty";
  for (const auto& s : p.avoid_sentences) EXPECT_EQ(std::find(kept.begin(), kept.end(), s), kept.end()) << s;
}

// Word errors of `recognizer` on commands `voice` says (none of them a prompt).
int errors_on(Recognizer& recognizer, const Voice& voice) {
  const std::vector<std::string> said = {"touch the small red circle", "touch the large white square",
                                         "this is a black token", "touch the green one and the blue one",
                                         "imagine a small yellow square", "touch the white circle"};
  std::vector<std::string> words = kWords;
  for (const auto& w : command_words()) words.push_back(w);
  recognizer.set_grammar(CommandGrammar{kWords, 3}.jsgf(), words);
  const Synthesizer synthesizer;
  int errors = 0;
  for (const auto& text : said)
    errors += word_errors(words_of(text), words_of(recognizer.recognize(synthesizer.speak(text, voice)).text));
  return errors;
}

TEST(AdaptAcousticModel, MapAdaptsTheModelToTheVoiceThatRead) {
  // en-us+f4, the voice the shipped model hears worst, reads 40 prompts.
  test::TempDir dir;
  const Voice voice{"en-us+f4"};
  const AdaptationResult r = adapt_acoustic_model(read_by(voice, 40, 11), dir / "f4");
  EXPECT_EQ(r.method, "map");
  EXPECT_EQ(r.utterances, 40);
  EXPECT_GE(r.aligned, 36);
  EXPECT_GT(r.audio_seconds, 30.0);
  for (const char* file : {"mdef", "means", "variances", "mixture_weights", "transition_matrices", "feat.params",
                           "noisedict", "adaptation.json"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "f4" / file)) << file;
  EXPECT_NE(test::read_bytes(dir / "f4" / "means"), test::read_bytes(AdaptationParams{}.base_model + "/means"));
  EXPECT_TRUE(model_mllr(dir / "f4").empty());
  Recognizer shipped;
  RecognizerParams adapted_params;
  adapted_params.model_dir = (dir / "f4").string();
  Recognizer adapted(adapted_params);
  const int before = errors_on(shipped, voice), after = errors_on(adapted, voice);
  EXPECT_LT(after, before) << "the shipped model: " << before << " word errors, the adapted: " << after;
  EXPECT_LE(after, 1);
}

TEST(AdaptAcousticModel, MllrLeavesATransformTheRecognizerApplies) {
  test::TempDir dir;
  AdaptationParams p;
  p.method = "mllr";
  const AdaptationResult r = adapt_acoustic_model(read_by(Voice{"en-us+m3"}, 12, 5), dir / "m3", p);
  EXPECT_EQ(r.method, "mllr");
  ASSERT_FALSE(model_mllr(dir / "m3").empty());
  EXPECT_EQ(test::read_bytes(dir / "m3" / "means"), test::read_bytes(p.base_model + "/means"));  // the means as shipped
  RecognizerParams rp;
  rp.model_dir = (dir / "m3").string();
  Recognizer recognizer(rp);  // loads the transform (a malformed one would fail here)
  Recognizer shipped;
  const int before = errors_on(shipped, Voice{"en-us+m3"}), after = errors_on(recognizer, Voice{"en-us+m3"});
  EXPECT_LT(after, before) << "the shipped model: " << before << " word errors, with the transform: " << after;
  const auto about = nlohmann::json::parse(test::read_bytes(dir / "m3" / "adaptation.json"));
  EXPECT_EQ(about.at("method"), "mllr");
  EXPECT_EQ(about.at("utterances"), 12);
}

}  // namespace
}  // namespace ris::speech
