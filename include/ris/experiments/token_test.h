// The Token Test (thesis 7.5, protocol in the brief), end to end in the simulated world.
//
// 20 tokens (circle/square × large/small × red, black, yellow, white, green) lie on the table in four rows as in
// Figure 7.13: large circles, large squares, small circles, small squares, the colours shuffled per row by the
// seed, with a little jitter and yaw; the seed also draws the camera height and the lighting.
//
// Training: each token but the small black circle is shown once, alone, at a random distance from the camera,
// and described with three words ("this is a red large square"). Test: items 1 to 23 of the Shortened Token
// Test; the small tokens are removed for parts 2 and 4. Every utterance goes espeak-ng → WAV → PocketSphinx →
// State Machine (with its confirmation, answered "yes" the same way), or straight to the State Machine as text.
// The robot perceives with its camera, predicts, recognizes and touches with the arm; an item is scored from the
// tokens the fingertip actually met: 1 when the first touch (of each token the item names) is right, 0.5 when
// only the examiner's second presentation is (the robot then touches its next-ranked object for each wrong
// token), else 0. A touch is right when the token touched has every word of the description.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/experiments/enrollment.h"
#include "ris/inference/predictor_factory.h"
#include "ris/robot/sim_robot.h"
#include "ris/sim/tabletop_scene.h"
#include "ris/speech/synthesizer.h"

namespace ris::experiments {

/// The words a person uses (issue 17): for words of the tokens ("red", "large", "circle"), the person's own
/// ("crimson", "big", "disc"; "rojo", "grande", "círculo"), and the language of the commands. The person
/// teaches and asks in them; the tokens, the items and the scoring stay the same (each item is scored by the
/// tokens its English words name).
struct PersonWords {
  std::string language = "en";  ///< "en", "es" or a language table's JSON file (language/language.h).
  std::map<std::string, std::string> words;  ///< A token word → the person's word; a word left out is kept.
  /// Throws InputError naming the bad entry: a key that is no token word, a word that is not one lower-case word
  /// or is one of the language's template words, two token words said alike, an unknown language.
  void validate() const;
  /// `english_command` as the person says it (language::say_in).
  std::string say(const std::string& english_command) const;
  /// The person's word for the token word `w` (`w` itself when the person uses it).
  std::string word(const std::string& w) const {
    const auto it = words.find(w);
    return it == words.end() ? w : it->second;
  }

  template <class V>
  void fields(V& v) {
    v("language", language)("words", words);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static PersonWords from_json(const nlohmann::json& j, const std::string& path = "vocabulary") {
    return config::from_json<PersonWords>(j, path);
  }
  /// A JSON file of PersonWords (examples/vocabularies/ has English synonyms and Spanish). Throws InputError
  /// naming the file and the bad field.
  static PersonWords read(const std::filesystem::path& file);
};

struct TokenTestItem {
  int number = 0;  ///< 1..36
  int part = 0;    ///< 1..6
  std::string text;
  bool small_removed() const { return part == 2 || part == 4 || part == 6; }
  /// Part 6 (items 24–36): acting on tokens and the logic of commands, scored by the examiner (examiner.h) from
  /// the simulator, each item from the layout as it was.
  bool acts() const { return part == 6; }
};
/// Items 1 to 36 of the Shortened Token Test (the thesis asked 1 to 23).
const std::vector<TokenTestItem>& token_test_items();
/// How the person teaches `token` in the training, in the tokens' words: "this is a red large square".
std::string teaching_of(const sim::Token& token);
/// The number of items of the test.
inline constexpr int kItemCount = 36;
/// `count` commands made from the templates of items 24 to 36 with other tokens of `scene`'s large ones in every
/// slot (and other plurals, manners, conditions), none of them one of the 36 or another: the check that part 6 is
/// answered by the language, not by scripts. Taken from the templates in turn; "between" only for two tokens at
/// least three widths apart, and half the conditions about a token on the table, half about a blue one that is
/// not. Numbered from 37, part 6. The same for the same seed. Throws InputError for a count outside 0..500 or a
/// layout of fewer than 4 large tokens.
std::vector<TokenTestItem> part6_combinations(const sim::TabletopScene& scene, int count, std::uint64_t seed);
/// The number of items the thesis asked (parts 1 to 5).
inline constexpr int kThesisItems = 23;

/// `scene` without its small tokens (parts 2, 4 and 6).
sim::TabletopScene without_small_tokens(sim::TabletopScene scene);

/// Where the relations taught beside the knowledge store `db` are kept: knowledge.db → knowledge_relations.db.
std::filesystem::path relations_store_path(const std::filesystem::path& db);

/// The voice a person says a command in the `repeat`-th time (0: the first): `slowdown` slower per repeat, at
/// least 80 words a minute.
speech::Voice repeat_voice(const speech::Voice& voice, int repeat, double slowdown);

struct TokenTestParams {
  std::uint64_t seed = 1;
  /// "ideal" or "realistic" (sim/imperfections.h): in the realistic world the robot calibrates its camera
  /// (hand-eye, sim/hand_eye.h) in the test scene before it looks, and carries that calibration to the camera's
  /// height in each training view (the same camera and arm: sim::carry_calibration_to).
  std::string world = "realistic";
  bool speech = true;        ///< espeak-ng → WAV → PocketSphinx; off: the commands go in as text.
  /// What the recognizer hears by: "full", ris listen's grammar (its default vocabulary of 31 words and every word
  /// known), or "test", only the words the test uses (the tokens', "token" and "one", and no new word offered;
  /// the easier setup), or
  /// "taught", ris listen's grammar without the person's words: those the robot has not heard it learns in the
  /// training by voice (the person confirms, rejects and spells: dialogue::NewWordParams).
  std::string grammar = "full";
  bool confirm = true;       ///< The State Machine repeats each command and waits for "yes".
  int items = 36;            ///< Items 1..items are asked (23: the thesis' test).
  /// Part 6's relations ("on", "next to", "away from", "between"): each shown this many times in training, on
  /// tables of their own, by moving a token and naming where it is. 0 with robot.relations.method "fixed" leaves
  /// them to the geometric definitions.
  int relation_demonstrations = 5;
  /// Training also shows a blue large square and a blue small circle that the test table does not have, so that
  /// "if there is a blue circle" (item 29) is a question of what is seen, not of a word never heard.
  bool show_blue = true;
  /// After the items, this many new commands made from part 6's templates with other tokens
  /// (part6_combinations, from the seed), acted and examined like items 24–36 and scored apart. They need the
  /// relations trained (relation_demonstrations > 0, or the fixed method).
  int combinations = 0;
  /// Who answers: ris' own predictor (the default); the thesis' enhanced predictor at the thesis' best
  /// parameters (Θ_min 0, ω_max 0.75) always answers the same commands beside it.
  std::string predictor = inference::kDefaultPredictor;
  inference::PredictorConfig config;  ///< Enhanced: Θ_min 0, ω_max 0.75 (the thesis' best) by default.
  robot::SimRobotParams robot;
  /// Tables 7.5 and 7.6: the enhanced predictor over Θ_min × ω_max (on the thesis' five features), and ris'
  /// over prior_scale × prior_weight (on params.robot.features), answering the commands as heard. Empty lists
  /// skip a sweep.
  std::vector<double> theta_mins = {0.0, 0.01, 0.05, 0.1};
  std::vector<double> omega_maxs = {0.25, 0.5, 0.75, 1.0};
  std::vector<double> prior_scales = {0.02, 0.05, 0.1, 0.5};
  std::vector<double> prior_weights = {0.25, 1.0, 4.0, 16.0};
  int threads = 0;           ///< Sweep threads, each with worlds of its own; 0: every core.
  /// Training: the camera's height above the token when it is shown [m].
  double show_distance_min_m = 0.55, show_distance_max_m = 1.0;
  /// The person's voices, taken in turn per utterance.
  std::vector<speech::Voice> voices = speech::evaluation_voices();
  /// A command the robot misheard is said again this much slower per repeat (0.15: 175 words a minute, then 149,
  /// then 122), as a person would; 0 (the default) says it again with the same audio. Slower espeak-ng speech is
  /// heard worse (README: "Repeats").
  double repeat_slowdown = 0.0;
  /// When not empty, every utterance (the person's and the robot's replies) is written here as WAV.
  std::filesystem::path audio_dir;
  /// Imagine the small black circle at the end (the tokens put away) and draw it.
  bool imagine = true;
  /// The person's words and language; English, the tokens' own words, by default. Another language is typed
  /// (speech false).
  PersonWords vocabulary;
  /// By voice: the person first enrolls (reads this many prompts of the robot's words, never the person's own
  /// words) and the robot hears by the model adapted to the person's voices.
  EnrollmentParams enrollment;
  /// Throws InputError naming the bad value.
  void validate() const;
  /// No sweep tables (the thesis' predictor at params.config still answers).
  void skip_sweeps() { theta_mins.clear(), omega_maxs.clear(), prior_scales.clear(), prior_weights.clear(); }

  template <class V>
  void fields(V& v) {
    v("seed", seed)("world", world)("speech", speech)("grammar", grammar)("confirm", confirm)("items", items)(
        "relation_demonstrations", relation_demonstrations)("show_blue", show_blue)("combinations", combinations)("predictor", predictor)("config", config)(
        "robot", robot)("theta_mins", theta_mins)("omega_maxs", omega_maxs)("prior_scales", prior_scales)(
        "prior_weights", prior_weights)("threads", threads)("show_distance_min_m", show_distance_min_m)(
        "show_distance_max_m", show_distance_max_m)("voices", voices)("repeat_slowdown", repeat_slowdown)(
        "audio_dir", audio_dir)("imagine", imagine)("vocabulary", vocabulary)("enrollment", enrollment);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static TokenTestParams from_json(const nlohmann::json& j, const std::string& path = "token_test") {
    return config::from_json<TokenTestParams>(j, path);
  }
};

/// One command's touch for one token named.
struct TokenTouch {
  std::vector<std::string> words;
  std::string predicted;                ///< The scene object the recognizer ranked first ("" if none there).
  double distance = 0.0;                ///< Its distance to the prediction.
  std::string first, second;            ///< Tokens touched on the first and the second presentation ("" none).
  bool first_right = false, second_right = false;
};

struct TokenTestAnswer {
  TokenTestItem item;
  std::string heard;                    ///< What the State Machine acted on.
  std::string reply;                    ///< The robot's reply.
  std::vector<TokenTouch> touches;      ///< Per token named (items 1–23).
  double score = 0.0;                   ///< 1, 0.5 or 0.
  // Part 6:
  std::vector<std::string> done;        ///< The robot's steps, with the simulator's tokens ("put red_large_disc on ...").
  std::string wrong;                    ///< Why the examiner scored the first presentation wrong ("" right).
  std::string wrong_again;              ///< ... and the second, when it was given.
  cv::Mat before, after;                ///< The camera's view before and after the first presentation.
};

/// One demonstration of a relation in training.
struct RelationDemonstration {
  std::string relation;                 ///< "next to"
  std::string said, heard;
  std::string moved;                    ///< The token the person moved.
  std::vector<std::string> references;  ///< The tokens it was put relative to.
  bool taught = false;
  std::string reply;
};

struct TokenTestRun {
  std::string predictor;                ///< E.g. "contextual", "enhanced (Θ_min 0, ω_max 0.75)".
  std::vector<TokenTestAnswer> answers;
  double score() const;
  /// The score of the answers that act (part 6, and new combinations).
  double acted_score() const;
};

struct TokenTestTraining {
  std::vector<std::string> said, heard;
  std::string token;                    ///< The token shown.
  double distance_m = 0.0;              ///< Camera to token.
  bool taught = false;
  cv::Mat view;                         ///< The camera's crop around the token.
};

struct SweepTable {
  std::string row_name, column_name;    ///< E.g. "Θ_min", "ω_max".
  std::vector<double> rows, columns;
  std::vector<std::vector<double>> score;  ///< [row][column]
  std::string to_markdown(double of) const;
};

struct TokenTestResult {
  TokenTestParams params;
  sim::TabletopScene scene;
  std::vector<TokenTestTraining> training;
  std::vector<RelationDemonstration> relation_training;
  TokenTestRun ours;                    ///< params.predictor, with speech when on.
  TokenTestRun thesis;                  ///< Enhanced at Θ_min 0, ω_max 0.75, on the commands as heard and the
                                        ///< thesis' five features of the same teachings.
  TokenTestRun combinations;            ///< params.combinations new commands, by params.predictor ...
  TokenTestRun thesis_combinations;     ///< ... and as heard by the thesis' predictor.
  SweepTable enhanced_sweep, ours_sweep;
  std::optional<reconstruction::Reconstruction> imagined_mental;  ///< The small black circle imagined ...
  std::optional<robot::ArmDrawing> imagined;                      ///< ... and drawn by the arm.
  std::string imagine_reply;
  int utterances = 0, recognized_words = 0, word_errors = 0;
  int repeats = 0;                      ///< Commands said again (repeated back wrong, or not understood).
  double audio_seconds = 0.0, decode_seconds = 0.0;
  cv::Mat scene_view, side_view;        ///< The camera's view of the full layout; the side camera's.
  /// The worst camera position error after calibration over the views, the test scene's and the training's
  /// carried ones (against the simulator's truth) [m];
  /// 0 in the ideal world.
  double calibration_error_m = 0.0;
  double seconds = 0.0;
  nlohmann::json to_json() const;
};

/// Runs one seed with a fresh knowledge store at `db` (it must not hold pushes). Progress lines go to
/// `progress`.
TokenTestResult run_token_test(const TokenTestParams& params, const std::filesystem::path& db,
                               const std::function<void(const std::string&)>& progress = {});

/// The scores over several seeds (ris' predictor and the thesis' beside it), with the speech errors.
struct TokenTestSeeds {
  std::vector<std::uint64_t> seeds;
  std::string ours_name, thesis_name;
  std::vector<double> ours, thesis;       ///< Per seed, of `items`.
  std::vector<double> ours_acted, thesis_acted;  ///< Per seed, of `acted` (items 24–36 asked).
  std::vector<double> ours_new, thesis_new;      ///< Per seed, of `combinations`.
  std::vector<int> words, word_errors;    ///< Per seed (0 words: as text).
  std::vector<double> seconds;            ///< Per seed [s].
  int items = 0, acted = 0, combinations = 0;
  double median_ours() const;
  double median_thesis() const;
  double lowest_ours() const;
  double lowest_thesis() const;
  int total_words() const;        ///< Words spoken over all seeds.
  int total_word_errors() const;  ///< ... and misheard.
  nlohmann::json to_json() const;
  /// The per-seed table with the median and the lowest, and the speech over all seeds.
  std::string to_markdown() const;
};

/// Runs `params` on every seed. The first keeps everything (its store at `first_db`, which must be fresh; its
/// sweeps, audio and drawing) and goes to `first`; the others skip the sweeps, the audio and the drawing, and
/// their stores (`scratch_dir`/knowledge_seed<S>.db, replaced if there) are removed after use.
TokenTestSeeds run_token_test_seeds(const TokenTestParams& params, const std::vector<std::uint64_t>& seeds,
                                    const std::filesystem::path& first_db, const std::filesystem::path& scratch_dir,
                                    TokenTestResult& first, const std::function<void(const std::string&)>& progress = {});

/// report.md (scene, training, per item the command heard, the prediction, the token touched and the score,
/// the sweep tables, the imagined small black circle) with scene.png, setup.png, training.png, imagined.png.
std::vector<std::filesystem::path> write_token_test_report(const TokenTestResult& result, const std::filesystem::path& dir,
                                                           const std::string& seeds_markdown = "");

}  // namespace ris::experiments
