// Hearing per voice: the Token Test's utterances said by a voice and recognized by the robot's grammar.
#include "ris/experiments/speech_eval.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

TEST(SpeechEval, EveryUtteranceOfTheTestIsSaidHeardAndCounted) {
  SpeechEvalParams p;
  p.voices = {speech::Voice{"flite:slt", 175, 50}, speech::Voice{"en-us+f2", 175, 50}};
  p.items = 3;
  const SpeechEvalResult r = run_speech_eval(p);
  ASSERT_EQ(r.voices.size(), 2u);
  for (const auto& v : r.voices) {
    // 20 tokens taught, items 1 to 3, "yes" and "no".
    EXPECT_EQ(v.utterances, 25) << v.voice.name;
    EXPECT_EQ(v.words, 20 * 6 + 3 + 3 + 4 + 2) << v.voice.name;
    EXPECT_LE(v.wrong + v.rejected, v.utterances);
    EXPECT_EQ(int(v.misheard.size()), v.wrong + v.rejected) << "fewer than 20: every one is listed";
    EXPECT_LT(v.wer(), 0.10) << v.voice.name << ": the voices the README reports hear at most a few percent wrong";
    EXPECT_GT(v.real_time_factor(), 0.0);
  }
  const std::string md = r.to_markdown();
  EXPECT_NE(md.find("| flite:slt@175 | 25 |"), std::string::npos) << md;
  EXPECT_EQ(r.to_json()["voices"][1]["voice"], "en-us+f2");
}

TEST(SpeechEval, InNoiseTheAcceptedAndTheWrongAreCountedAndNoiseAloneIsTried) {
  SpeechEvalParams p;
  p.voices = {speech::Voice{"en-us+f2", 175, 50}};
  p.items = 1;
  p.noises = {"white", "babble"};
  p.snrs_db = {30.0, 0.0};
  p.noise_only = 3;
  const SpeechEvalResult r = run_speech_eval(p);
  ASSERT_EQ(r.voices.size(), 1u);
  const auto& noisy = r.voices[0].noisy;
  ASSERT_EQ(noisy.size(), 4u);  // two noises × two ratios
  for (const auto& c : noisy) {
    EXPECT_EQ(c.utterances, 23);  // 20 tokens, item 1, yes, no
    EXPECT_LE(c.accepted, c.utterances);
    EXPECT_LE(c.wrong, c.accepted);
  }
  // At 30 dB the noise changes little: at most a few more words wrong than clean.
  EXPECT_LE(noisy[0].accepted_wer(), r.voices[0].wer() + 0.05);
  ASSERT_EQ(r.noise_only.size(), 3u);  // white, babble, silence
  EXPECT_EQ(r.noise_only[2].noise, "silence");
  EXPECT_EQ(r.noise_only[2].rejected, 3) << "digital silence is never a command";
  for (const auto& q : r.noise_only) EXPECT_EQ(q.clips, 3);
  EXPECT_NE(r.to_markdown().find("| babble | 3 |"), std::string::npos) << r.to_markdown();
  SpeechEvalParams bad = p;
  bad.noises = {"pink"};
  RIS_EXPECT_THROW_MSG(bad.validate(), InputError, "'pink'");
  bad = p;
  bad.snrs_db = {90.0};
  RIS_EXPECT_THROW_MSG(bad.validate(), InputError, "SNR 90");
}

TEST(SpeechEval, TheRejectionCurveCountsEachGarbageProbabilityApart) {
  SpeechEvalResult r;
  auto add = [&](double g, const std::string& noise, double snr, bool speech, bool accepted, bool right, int words, int errors) {
    HeardSample h;
    h.garbage_probability = g, h.noise = noise, h.snr_db = snr, h.speech = speech, h.accepted = accepted, h.right = right;
    h.words = words, h.word_errors = errors;
    r.samples.push_back(h);
  };
  // Without the garbage model: clean right, 10 dB both accepted (one wrong by 2 of 4 words), noise accepted.
  add(0.0, "clean", 0, true, true, true, 4, 0);
  add(0.0, "clean", 0, true, true, true, 4, 0);
  add(0.0, "white", 10, true, true, false, 4, 2);
  add(0.0, "white", 10, true, true, true, 4, 0);
  add(0.0, "white", 20, true, true, false, 4, 4);  // another ratio: not in the 10 dB columns
  add(0.0, "white alone", 0, false, true, false, 0, 1);
  // With it: one clean rejected, the wrong one at 10 dB rejected, the noise rejected.
  add(0.1, "clean", 0, true, false, false, 4, 4);
  add(0.1, "clean", 0, true, true, true, 4, 0);
  add(0.1, "white", 10, true, false, false, 4, 4);
  add(0.1, "white", 10, true, true, true, 4, 0);
  add(0.1, "white alone", 0, false, false, false, 0, 0);
  const auto curve = r.rejection_curve(10.0);
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_EQ(curve[0].garbage_probability, 0.0);
  EXPECT_EQ(curve[0].clean_rejected, 0.0);
  EXPECT_EQ(curve[0].noisy_wrong, 0.5);
  EXPECT_EQ(curve[0].noisy_accepted_wer, 2.0 / 8.0);
  EXPECT_EQ(curve[0].alone_rejected, 0.0);
  EXPECT_EQ(curve[1].garbage_probability, 0.1);
  EXPECT_EQ(curve[1].clean_rejected, 0.5);
  EXPECT_EQ(curve[1].noisy_rejected, 0.5);
  EXPECT_EQ(curve[1].noisy_wrong, 0.0);
  EXPECT_EQ(curve[1].noisy_accepted_wer, 0.0);
  EXPECT_EQ(curve[1].alone_rejected, 1.0);
  const cv::Mat figure = r.rejection_figure(10.0);
  EXPECT_FALSE(figure.empty());
  // The same garbage probability with the cross-check is a row of its own, after those without it.
  for (const bool accepted : {true, false}) {
    HeardSample h;
    h.cross_check = true, h.noise = "white", h.snr_db = 10, h.accepted = accepted, h.right = accepted, h.words = 4;
    r.samples.push_back(h);
  }
  const auto both = r.rejection_curve(10.0);
  ASSERT_EQ(both.size(), 3u);
  EXPECT_FALSE(both[0].cross_check);
  EXPECT_FALSE(both[1].cross_check);
  EXPECT_TRUE(both[2].cross_check);
  EXPECT_EQ(both[2].garbage_probability, 0.0);
  EXPECT_EQ(both[2].noisy_rejected, 0.5);
  EXPECT_EQ(both[2].noisy_wrong, 0.0);
  EXPECT_EQ(both[0].noisy_wrong, 0.5);  // the row without it is unchanged
  EXPECT_NE(r.to_markdown().find("| 0 | on |"), std::string::npos);
  EXPECT_FALSE(r.rejection_figure(10.0).empty());
}

TEST(SpeechEval, HumanRecordingsAreHeardByTheirOwnGrammar) {
  // pocketsphinx-testdata's cards: five people's recordings of playing cards ("eight of spades four of clubs
  // seven of hearts"), installed by scripts/install-deps.sh.
  const RecordedScore r = recognize_recordings("/usr/share/pocketsphinx/test/data/cards");
  EXPECT_EQ(r.utterances, 5);
  EXPECT_EQ(r.words, 21);
  for (const auto& [said, heard] : r.heard) std::cout << "'" << said << "' heard as '" << heard << "'\n";
  std::cout << "cards: WER " << 100.0 * r.wer() << " %\n";
  EXPECT_LE(r.wer(), 0.10) << "human speech is heard, not only synthetic voices";
  RIS_EXPECT_THROW_MSG(recognize_recordings("/nonexistent/cards"), InputError, "cards.gram", "pocketsphinx-testdata");
}

TEST(SpeechEval, AnEnrolledVoiceIsHeardByItsOwnModel) {
  // en-us+f4, the voice the shipped model hears worst, without and with 40 prompts of enrollment.
  SpeechEvalParams p;
  p.voices = {speech::Voice{"en-us+f4"}};
  p.items = 5;
  const SpeechEvalResult shipped = run_speech_eval(p);
  p.enrollment.prompts = 40;
  p.enrollment.seed = 3;
  const SpeechEvalResult enrolled = run_speech_eval(p);
  const VoiceScore& before = shipped.voices.at(0);
  const VoiceScore& after = enrolled.voices.at(0);
  EXPECT_EQ(before.enrollment.utterances, 0);
  EXPECT_EQ(after.enrollment.utterances, 40);
  EXPECT_GE(after.enrollment.aligned, 30);
  EXPECT_LT(after.word_errors, before.word_errors);
  EXPECT_NE(enrolled.to_markdown().find("enrolled first: 40 prompts"), std::string::npos);
  EXPECT_EQ(enrolled.to_json()["voices"][0]["enrollment"]["utterances"], 40);
  // The enrolled model was a temporary folder: nothing of it is named in the result.
  EXPECT_FALSE(enrolled.to_json()["voices"][0]["enrollment"].contains("model_dir"));
}

TEST(SpeechEval, BadParametersAreNamed) {
  SpeechEvalParams p;
  p.grammar = "open";
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "'open'", "full or test");
  p = {};
  p.items = 37;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "items = 37");
  p = {};
  p.voices.clear();
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "no voice");
  p = {};
  p.recognizer.word_insertion_penalty = 0.0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "word_insertion_penalty");
  p = {};
  p.recognizer.vtln_warp = 2.0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "vtln_warp");
  p = {};
  p.garbage_sweep = {0.1, 3.0};
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "garbage probability 3");
  p = {};
  p.enrollment.prompts = -1;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "prompts = -1");
  p = {};
  p.enrollment.words = "all";
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "'all'");
  p = {};
  p.enrollment.adaptation.method = "vtln";
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "'vtln'");
}

}  // namespace
}  // namespace ris::experiments
