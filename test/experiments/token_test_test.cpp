// The Token Test end to end: the layout, the protocol, the scores read from the fingertip, and the report.
#include "ris/experiments/token_test.h"
#include "ris/dialogue/state_machine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "ris/core/error.h"
#include "ris/grounding/store.h"
#include "ris/speech/grammar.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

using test::TempDir;

class TokenTest : public test::MujocoTest {};

TEST_F(TokenTest, TheItemsHaveTheirPartsAndTheSmallTokensGoInPartsTwoFourAndSix) {
  EXPECT_EQ(without_small_tokens(sim::token_test_layout(1)).tokens.size(), 10u);
  const auto& items = token_test_items();
  ASSERT_EQ(items.size(), 36u);
  EXPECT_EQ(items[7].text, "touch the yellow square");
  EXPECT_TRUE(items[7].small_removed());
  EXPECT_FALSE(items[11].small_removed());
  EXPECT_EQ(items[22].part, 5);
  for (std::size_t k = 0; k < items.size(); ++k) {
    EXPECT_EQ(items[k].number, int(k) + 1);
    EXPECT_EQ(items[k].acts(), k >= std::size_t(kThesisItems)) << items[k].text;
    // Every item is a command of the language, and part 6's are orders beyond the thesis' touches.
    const dialogue::Command c = dialogue::parse_command(items[k].text);
    EXPECT_NE(c.kind, dialogue::CommandKind::unknown) << items[k].text << ": " << c.error;
  }
  EXPECT_TRUE(items[23].small_removed());
  EXPECT_EQ(items[35].text, "in addition to touching the yellow circle, touch the black circle");
  EXPECT_EQ(relations_store_path("out/knowledge.db"), std::filesystem::path("out/knowledge_relations.db"));
  TokenTestParams p;
  p.items = 0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "items = 0");
  p = {};
  p.theta_mins = {-1};
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "theta_mins");
  p = {};
  p.show_distance_min_m = 2;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "show distances");
  p = {};
  p.repeat_slowdown = 0.5;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "repeat_slowdown = 0.5");
  // A command said again: slower each time, never below 80 words a minute.
  const speech::Voice v{"en-us+f2", 175, 50};
  EXPECT_EQ(repeat_voice(v, 0, 0.15).rate_wpm, 175);
  EXPECT_EQ(repeat_voice(v, 1, 0.15).rate_wpm, 149);
  EXPECT_EQ(repeat_voice(speech::Voice{"en-us", 200, 50}, 2, 0.1).rate_wpm, 160);
  EXPECT_EQ(repeat_voice(v, 2, 0.0).rate_wpm, 175);
  EXPECT_EQ(repeat_voice(speech::Voice{"en-us", 100, 50}, 2, 0.3).rate_wpm, 80);
  EXPECT_EQ(repeat_voice(v, 1, 0.15).name, "en-us+f2");
}

// New commands from part 6's templates: other tokens in every slot, none of them an item or said twice, every
// template used, each a command of the language; the same for the same seed.
TEST_F(TokenTest, NewCombinationsComeFromEveryTemplateAndAreNoneOfTheItems) {
  const sim::TabletopScene layout = sim::token_test_layout(3);
  const std::vector<TokenTestItem> made = part6_combinations(layout, 50, 3);
  ASSERT_EQ(made.size(), 50u);
  std::set<std::string> texts, items;
  for (const auto& item : token_test_items()) items.insert(item.text);
  const std::vector<sim::Token> large = without_small_tokens(layout).tokens;
  std::set<std::string> relations, connectives;
  for (std::size_t k = 0; k < made.size(); ++k) {
    EXPECT_EQ(made[k].number, kItemCount + int(k) + 1);
    EXPECT_TRUE(made[k].acts());
    EXPECT_TRUE(texts.insert(made[k].text).second) << "said twice: " << made[k].text;
    EXPECT_FALSE(items.count(made[k].text)) << "one of the 36: " << made[k].text;
    const dialogue::Command c = dialogue::parse_command(made[k].text);
    if (c.kind == dialogue::CommandKind::touch) {  // the thesis' "touch A and B" keeps its own path
      EXPECT_NE(made[k].text.find(" and "), std::string::npos) << made[k].text;
      connectives.insert("and");
      continue;
    }
    ASSERT_EQ(c.kind, dialogue::CommandKind::order) << made[k].text << ": " << c.error;
    for (const auto& a : c.order.actions) {
      if (a.verb == language::Verb::put) relations.insert(a.relation.words);
      if (a.instrument) connectives.insert("with");
      if (a.targets.size() > 1) connectives.insert(a.connective == language::Connective::any_of ? "or" : "and");
    }
    // Every token named ("the red circle") is one of the large tokens on the table, but the blue one asked about.
    const std::vector<std::string> w = speech::words_of(made[k].text);
    for (std::size_t i = 0; i + 1 < w.size(); ++i)
      if ((w[i + 1] == "circle" || w[i + 1] == "square") && w[i] != "blue")
        EXPECT_TRUE(std::any_of(large.begin(), large.end(), [&](const sim::Token& t) {
          return t.color == w[i] && (t.shape == sim::TokenShape::disc) == (w[i + 1] == "circle");
        })) << made[k].text;
  }
  EXPECT_EQ(relations, (std::set<std::string>{"on", "next to", "away from", "between"}));
  EXPECT_EQ(connectives, (std::set<std::string>{"and", "or", "with"}));
  for (const char* part : {"if there is a blue", "instead of", "in addition to touching", "- no -", "slowly", "except the"})
    EXPECT_TRUE(std::any_of(texts.begin(), texts.end(), [&](const std::string& t) { return t.find(part) != std::string::npos; })) << part;
  // The same for the same seed; another seed asks other commands.
  const auto again = part6_combinations(layout, 50, 3), other = part6_combinations(layout, 50, 4);
  for (std::size_t k = 0; k < made.size(); ++k) EXPECT_EQ(again[k].text, made[k].text);
  EXPECT_FALSE(std::equal(made.begin(), made.end(), other.begin(), [](const auto& a, const auto& b) { return a.text == b.text; }));
  EXPECT_TRUE(part6_combinations(layout, 0, 3).empty());
  RIS_EXPECT_THROW_MSG(part6_combinations(layout, 501, 3), InputError, "combinations = 501");
  TokenTestParams p;
  p.combinations = -1;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "combinations = -1");
}

// The figure CI keeps: every item, spoken and confirmed, at the default parameters, in the realistic world the
// robot calibrates in (no seed below 34 of 36), part 6 with the relations taught by voice.
TEST_F(TokenTest, ByVoiceTheRobotPassesTheTestAndImaginesTheTokenItNeverSaw) {
  const TempDir dir;
  TokenTestParams p;
  p.skip_sweeps();
  p.audio_dir = dir.path() / "audio";
  // The thesis' predictor beside it at ω_max 1, where it misses some items of seed 1 on the first touch and gets
  // them on the second (19.5 of 23), so that every case of the scoring is met.
  p.config.enhanced.omega_max = 1.0;
  p.combinations = 13;  // the templates of part 6 in turn, with other tokens
  // The grammar of the test's own words, where the speech path's WER bound below holds (≤ 2 %); with ris listen's
  // full grammar, the default, seed 1 scores 36/36 at a WER of 6 % (misheard commands refused and said again),
  // and `ris experiment speech` reports it per voice (issue 17).
  p.grammar = "test";
  const TokenTestResult r = run_token_test(p, dir.path() / "k.db");
  ASSERT_EQ(r.training.size(), 21u) << "all but the small black circle, and the two blue tokens";
  for (const auto& t : r.training) EXPECT_TRUE(t.taught) << t.token;
  ASSERT_EQ(r.relation_training.size(), 20u) << "four relations, five times each";
  int relations_taught = 0;
  for (const auto& d : r.relation_training) relations_taught += d.taught;
  EXPECT_GE(relations_taught, 17) << "a demonstration is lost when the robot mishears it three times";
  ASSERT_EQ(r.ours.answers.size(), 36u);
  std::cout << "Token Test seed 1 by voice: " << r.ours.predictor << " " << r.ours.score() << "/36, " << r.thesis.predictor
            << " " << r.thesis.score() << "/36, WER " << 100.0 * r.word_errors / r.recognized_words << " %, "
            << r.seconds << " s\n";
  EXPECT_GE(r.ours.score(), 34.0);
  EXPECT_EQ(r.thesis.answers.size(), 36u);
  // Part 6: scored by the examiner, a reason for every point lost, and the scene before and after.
  double part6 = 0;
  for (const auto& a : r.ours.answers) {
    if (!a.item.acts()) continue;
    part6 += a.score;
    EXPECT_EQ(a.score == 1.0, a.wrong.empty()) << a.item.text << ": " << a.wrong;
    EXPECT_FALSE(a.before.empty());
    EXPECT_FALSE(a.after.empty());
  }
  EXPECT_GE(part6, 12.0);
  ASSERT_EQ(r.combinations.answers.size(), 13u);
  EXPECT_EQ(r.thesis_combinations.answers.size(), 13u);
  std::cout << "13 new combinations: " << r.combinations.score() << " (thesis' " << r.thesis_combinations.score() << ")\n";
  EXPECT_GE(r.combinations.score(), 12.0);
  for (const auto& a : r.combinations.answers) EXPECT_EQ(a.score == 1.0, a.wrong.empty()) << a.item.text << ": " << a.wrong;
  // The scores follow the touches: 1 when every first touch is right, 0.5 when every token is right by its second
  // touch at the latest, else 0; and a right touch is a token with every word asked (the thesis' predictor,
  // which misses some on this seed, gives every case).
  int halves = 0;
  for (const auto* run : {&r.ours, &r.thesis})
    for (const auto& a : run->answers) {
      if (a.item.acts()) continue;
      bool first = true, second = true;
      for (const auto& t : a.touches) {
        first = first && t.first_right;
        second = second && (t.first_right || t.second_right);
        EXPECT_EQ(t.first_right, !t.first.empty() && std::all_of(t.words.begin(), t.words.end(), [&](const std::string& w) {
                    return t.first.find(w == "circle" ? "disc" : w) != std::string::npos;
                  })) << a.item.text << ": " << t.first;
        if (t.first_right) {
          EXPECT_TRUE(t.second.empty()) << "no second presentation after a right touch";
        }
      }
      EXPECT_EQ(a.score, first ? 1.0 : second ? 0.5 : 0.0) << a.item.text;
      halves += a.score == 0.5;
    }
  EXPECT_GT(halves, 0) << "seed 1's thesis run at ω_max 1 has second-presentation points";
  EXPECT_LE(double(r.word_errors) / r.recognized_words, 0.02);
  EXPECT_GT(r.utterances, 2 * (21 + 20 + 36 + 13)) << "every command and its yes";
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "audio" / "000_person.wav"));
  // Items with the small tokens removed are answered among the large ones.
  for (const auto& a : r.ours.answers) {
    if (!a.item.small_removed()) continue;
    for (const auto& t : a.touches) EXPECT_NE(t.first.find("large"), std::string::npos) << t.first;
  }
  ASSERT_TRUE(r.imagined);
  EXPECT_EQ(r.imagined->drawn.status, sim::ActionStatus::done);
  const auto files = write_token_test_report(r, dir.path() / "report");
  for (const char* f : {"report.md", "scene.png", "setup.png", "training.png", "imagined.png", "token_test.json", "part6.png", "item24.png",
                        "item36.png"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "report" / f)) << f;
  // A store that already holds teachings is not a fresh start.
  RIS_EXPECT_THROW_MSG(run_token_test(p, dir.path() / "k.db"), InputError, "already holds");
}

// A voice the recognizer often mishears (espeak-ng's plain en-us, slow): the person says "no" to a wrong
// repetition and says the command again, and the robot acts only on what it repeated and was told yes to.
TEST_F(TokenTest, AMisheardCommandIsRefusedAndSaidAgain) {
  const TempDir dir;
  TokenTestParams p;
  p.world = "ideal";  // the mechanics; the realistic world is the figure test's
  p.items = 7;
  p.imagine = false;
  p.skip_sweeps();
  p.voices = {speech::Voice{"en-us", 140, 50}};
  const TokenTestResult r = run_token_test(p, dir.path() / "k.db");
  const int commands = int(r.training.size()) + p.items;
  std::cout << r.utterances << " utterances for " << commands << " commands, " << r.word_errors << " word errors\n";
  EXPECT_GT(r.utterances, 2 * commands) << "some commands were said again";
  EXPECT_GT(r.repeats, 0);
  int taught = 0;
  for (const auto& t : r.training) {
    if (!t.taught) continue;
    ++taught;
    EXPECT_EQ(t.heard, t.said) << t.token << ": taught only what was confirmed";
  }
  // This voice is misheard often, the more so in the grammar of part 6's orders (11 of 21 taught, seed 1): what
  // this test holds is that only what was confirmed is taught.
  EXPECT_GE(taught, 8);
  for (const auto& a : r.ours.answers) {
    if (a.heard.empty()) continue;
    EXPECT_EQ(a.heard, a.item.text) << "acted only on what was confirmed";
  }
}

TEST_F(TokenTest, SeveralSeedsKeepTheFirstWholeAndTheScoresOfAll) {
  const TempDir dir;
  TokenTestParams p;
  p.world = "ideal";  // the mechanics; the realistic world is the figure test's
  p.speech = false, p.confirm = false, p.items = 2, p.imagine = false;
  p.skip_sweeps();
  TokenTestResult first;
  const TokenTestSeeds runs = run_token_test_seeds(p, {3, 4}, dir.path() / "first.db", dir.path(), first);
  ASSERT_EQ(runs.ours.size(), 2u);
  EXPECT_EQ(first.params.seed, 3u);
  EXPECT_EQ(runs.ours[0], first.ours.score());
  EXPECT_EQ(runs.items, 2);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "first.db"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "knowledge_seed4.db")) << "the other seeds' stores are removed";
  EXPECT_NE(runs.to_markdown().find("| 4 |"), std::string::npos) << runs.to_markdown();
  EXPECT_EQ(runs.median_ours(), 0.5 * (runs.ours[0] + runs.ours[1]));
  RIS_EXPECT_THROW_MSG(run_token_test_seeds(p, {}, dir.path() / "x.db", dir.path(), first), InputError, "no seeds");
}

TEST_F(TokenTest, TheSweepsFillTheirTables) {
  const TempDir dir;
  TokenTestParams p;
  p.world = "ideal";  // the mechanics; the realistic world is the figure test's
  p.speech = false;
  p.confirm = false;
  p.items = 4;
  p.imagine = false;
  p.theta_mins = {0.0, 0.1};
  p.omega_maxs = {0.75};
  p.prior_scales = {0.1};
  p.prior_weights = {1.0, 4.0};
  const TokenTestResult r = run_token_test(p, dir.path() / "k.db");
  EXPECT_EQ(r.utterances, 21 + 4) << "as text, no confirmation asked (19 tokens and the 2 blue ones shown)";
  ASSERT_EQ(r.enhanced_sweep.score.size(), 2u);
  ASSERT_EQ(r.enhanced_sweep.score[0].size(), 1u);
  EXPECT_EQ(r.enhanced_sweep.score[0][0], r.thesis.score()) << "the thesis' run is its cell of the table";
  ASSERT_EQ(r.ours_sweep.score.size(), 1u);
  ASSERT_EQ(r.ours_sweep.score[0].size(), 2u);
  EXPECT_EQ(r.ours_sweep.score[0][0], r.ours.score()) << "the defaults";
  EXPECT_NE(r.enhanced_sweep.to_markdown(4).find("| Θ_min \\ ω_max | 0.75 |"), std::string::npos)
      << r.enhanced_sweep.to_markdown(4);
}

TEST_F(TokenTest, InThePersonsOwnLanguageTheRobotPassesAndTheScoringFollowsTheTokens) {
  // Spanish, typed, confirmed with "sí": taught "esto es un cuadrado rojo grande", asked "toca el círculo blanco
  // pequeño"; each item is scored by the tokens its English words name.
  const TempDir dir;
  TokenTestParams p;
  p.speech = false;
  p.items = kThesisItems;
  p.imagine = false;
  p.skip_sweeps();
  p.vocabulary.language = "es";
  p.vocabulary.words = {{"red", "rojo"},    {"green", "verde"},  {"blue", "azul"},      {"yellow", "amarillo"},
                        {"white", "blanco"}, {"black", "negro"},  {"large", "grande"},   {"small", "pequeño"},
                        {"circle", "círculo"}, {"square", "cuadrado"}};
  const TokenTestResult r = run_token_test(p, dir.path() / "k.db");
  ASSERT_FALSE(r.training.empty());
  for (const auto& t : r.training) {
    EXPECT_TRUE(t.taught) << t.token;
    ASSERT_GE(t.said.size(), 3u);
    EXPECT_EQ(t.said[0], "esto") << t.token;
  }
  ASSERT_EQ(r.ours.answers.size(), std::size_t(kThesisItems));
  EXPECT_EQ(r.ours.answers[11].heard, "toca el círculo blanco pequeño");  // item 12
  EXPECT_EQ(r.ours.answers[15].heard, "toca el círculo rojo y el cuadrado verde");  // item 16
  std::cout << "Spanish, seed 1: " << r.ours.score() << "/" << kThesisItems << "; the thesis' " << r.thesis.score() << "\n";
  EXPECT_GE(r.ours.score(), 22.0);
  // The store holds the person's words.
  grounding::Store store(dir.path() / "k.db");
  const auto words = store.cloud().words();
  EXPECT_NE(std::find(words.begin(), words.end(), "círculo"), words.end());
  EXPECT_EQ(std::find(words.begin(), words.end(), "circle"), words.end());
}

TEST(PersonWords, BadVocabulariesAreNamed) {
  PersonWords v;
  v.words = {{"red", "crimson"}, {"circle", "disc"}};
  EXPECT_NO_THROW(v.validate());
  EXPECT_EQ(v.say("touch the red circle and the large square"), "touch the crimson disc and the large square");
  v.words = {{"purple", "violet"}};
  RIS_EXPECT_THROW_MSG(v.validate(), InputError, "'purple'", "no word of the tokens");
  v.words = {{"red", "green"}};
  RIS_EXPECT_THROW_MSG(v.validate(), InputError, "two token words", "'green'");
  v.words = {{"red", "dark red"}};
  RIS_EXPECT_THROW_MSG(v.validate(), InputError, "'dark red'", "one lower-case word");
  v.words = {{"circle", "touch"}};
  RIS_EXPECT_THROW_MSG(v.validate(), InputError, "'touch'", "a word of the commands");
  v.language = "es";
  v.words = {{"circle", "toca"}};
  RIS_EXPECT_THROW_MSG(v.validate(), InputError, "'toca'", "a word of the commands in 'es'");
  v.words.clear();
  TokenTestParams p;
  p.vocabulary = v;  // Spanish, with speech on
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "'es'", "typed");
  RIS_EXPECT_THROW_MSG(PersonWords::from_json({{"words", {{"red", 3}}}}), InputError, "vocabulary.words.red");
}

TEST(TokenTestParams, JsonRoundTripsAndNamesBadFields) {
  TokenTestParams p;
  p.seed = 8;
  p.speech = false;
  p.confirm = false;
  p.items = 10;
  p.predictor = "enhanced";
  p.config.enhanced.theta_min = 0.01;
  p.robot.metric = inference::Metric::euclidean;
  p.robot.drawing.capture_scale = 2;
  p.theta_mins = {0.0, 0.02};
  p.omega_maxs.clear();
  p.prior_scales = {0.1};
  p.prior_weights = {2.0};
  p.threads = 2;
  p.show_distance_min_m = 0.6;
  p.show_distance_max_m = 0.9;
  p.voices = {speech::Voice{"en-us", 150, 40}};
  p.audio_dir = "/tmp/token_audio";
  p.imagine = false;
  const TokenTestParams q = TokenTestParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.items, 10);
  EXPECT_FALSE(q.speech);
  EXPECT_EQ(q.predictor, "enhanced");
  EXPECT_EQ(q.robot.metric, inference::Metric::euclidean);
  EXPECT_EQ(q.theta_mins, p.theta_mins);
  EXPECT_TRUE(q.omega_maxs.empty());
  ASSERT_EQ(q.voices.size(), 1u);
  EXPECT_EQ(q.voices[0].name, "en-us");
  EXPECT_EQ(q.voices[0].rate_wpm, 150);
  EXPECT_EQ(q.audio_dir, std::filesystem::path("/tmp/token_audio"));
  EXPECT_FALSE(q.imagine);
  RIS_EXPECT_THROW_MSG(TokenTestParams::from_json({{"theta_mins", {0.0, "x"}}}), InputError,
                       "token_test.theta_mins[1]: expected a number, got 'x'");
  RIS_EXPECT_THROW_MSG(TokenTestParams::from_json({{"robot", {{"metric", "cosine"}}}}), InputError,
                       "token_test.robot.metric: expected euclidean or predictor, got 'cosine'");
  RIS_EXPECT_THROW_MSG(TokenTestParams::from_json({{"item", 3}}), InputError, "token_test.item",
                       "unknown field 'item'");
  RIS_EXPECT_THROW_MSG(TokenTestParams::from_json({{"items", 99}}), InputError, "items = 99");
  TokenTestParams ideal;
  ideal.world = "ideal";
  EXPECT_EQ(TokenTestParams::from_json(ideal.to_json()).world, "ideal");
  EXPECT_EQ(TokenTestParams{}.world, "realistic");
  RIS_EXPECT_THROW_MSG(TokenTestParams::from_json({{"world", "perfect"}}).validate(), InputError, "perfect");
}

}  // namespace
}  // namespace ris::experiments
