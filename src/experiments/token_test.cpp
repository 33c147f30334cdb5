#include "ris/experiments/token_test.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <atomic>
#include <exception>
#include <mutex>
#include <numeric>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <thread>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/core/text.h"
#include "ris/dialogue/voice.h"
#include "ris/experiments/plot.h"
#include "ris/experiments/report_files.h"
#include "ris/language/language.h"
#include "ris/sim/hand_eye.h"
#include "ris/sim/offscreen_camera.h"
#include "ris/speech/grammar.h"
#include "token_test_person.h"

namespace ris::experiments {

namespace {

using detail::Forward;
using detail::Person;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The token never shown in training, left for the robot to infer (thesis 7.5).
bool never_shown(const sim::Token& t) {
  return t.color == "black" && t.size == sim::TokenSize::small && t.shape == sim::TokenShape::disc;
}

// The token the fingertip met, if it has every word of the description.
bool right_touch(const sim::TabletopScene& scene, const std::vector<std::string>& words, const std::string& geom) {
  for (const auto& t : scene.tokens) {
    if (t.name != geom) continue;
    const auto have = sim::token_words(t);
    return std::all_of(words.begin(), words.end(),
                       [&](const std::string& w) { return std::find(have.begin(), have.end(), w) != have.end(); });
  }
  return false;
}

// Scores the robot's last touch against what the item asked, giving the second presentation when needed.
TokenTestAnswer score_item(robot::SimRobot& robot, const sim::TabletopScene& scene, const TokenTestItem& item,
                           const std::string& heard, const dialogue::Outcome& outcome, bool acted) {
  TokenTestAnswer a;
  a.item = item;
  a.heard = heard;
  a.reply = outcome.report;
  const auto asked = dialogue::parse_command(item.text).descriptions;
  const auto& attempts = robot.last_touch();
  bool first_all = acted, second_all = acted;
  for (std::size_t i = 0; i < asked.size(); ++i) {
    TokenTouch t;
    t.words = asked[i];
    if (acted && i < attempts.size()) {
      const auto& at = attempts[i];
      if (!at.ranking.matches.empty()) {
        t.predicted = at.perception.truth[at.ranking.matches[0].index];
        t.distance = at.ranking.matches[0].distance;
      }
      t.first = at.touched;
      t.first_right = right_touch(scene, asked[i], t.first);
    }
    first_all = first_all && t.first_right;
    a.touches.push_back(t);
  }
  if (!first_all && acted) {
    for (std::size_t i = 0; i < a.touches.size(); ++i) {
      TokenTouch& t = a.touches[i];
      if (t.first_right) continue;
      if (i < robot.last_touch().size() && robot.touch_next(i).ok) {
        t.second = robot.last_touch()[i].touched;
        t.second_right = right_touch(scene, asked[i], t.second);
      }
      second_all = second_all && t.second_right;
    }
  }
  a.score = first_all ? 1.0 : second_all && acted ? 0.5 : 0.0;
  return a;
}

// The test phase on commands given as text (the heard ones), for a predictor: no confirmation.
TokenTestRun answer_as_text(robot::SimRobot& robot, inference::Predictor& predictor, const std::string& name,
                            const std::vector<TokenTestItem>& items, const std::vector<std::string>& heard,
                            sim::SimWorld& full, sim::SimWorld& large, const std::string& language) {
  TokenTestRun run;
  run.predictor = name;
  robot.set_predictor(predictor);
  dialogue::StateMachine machine(robot, {.confirm = false, .language = language});
  for (std::size_t k = 0; k < items.size(); ++k) {
    sim::SimWorld& world = items[k].small_removed() ? large : full;
    robot.set_world(world);
    const dialogue::Turn t = machine.hear(heard[k]);
    run.answers.push_back(score_item(robot, world.scene(), items[k], heard[k], t.outcome, t.acted));
  }
  return run;
}

// A parameter set: the predictor, its parameters, and the features it answers on.
struct SweepPoint {
  std::string predictor;
  inference::PredictorConfig config;
  bool thesis_features = false;
};

// Each thread answers its share of the parameter sets in worlds of its own, reset for every set.

std::vector<TokenTestRun> sweep(const std::vector<SweepPoint>& configs, const grounding::SemanticPointCloud& knowledge,
                                 const grounding::SemanticPointCloud& thesis_knowledge, const TokenTestParams& params,
                                 unsigned threads, const std::vector<TokenTestItem>& items,
                                 const std::vector<std::string>& heard, const sim::TabletopScene& scene,
                                 const sim::CameraCalibration& calibration) {
  std::vector<TokenTestRun> runs(configs.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      // The tokens held where they lie: the parameter sets differ in what they predict, not in how a touch moves
      // a token (free tokens move less than 0.1 mm under one, README), and 16 free tokens' contacts were 80 % of a
      // realistic sweep's time.
      sim::TabletopScene fixed = scene;
      fixed.free_tokens = false;
      sim::SimWorld full(fixed), large(without_small_tokens(fixed));
      full.set_calibration(calibration), large.set_calibration(calibration);
      std::optional<robot::SimRobot> ours, thesis;  // on each feature set
      robot::SimRobotParams thesis_params = params.robot;
      thesis_params.features = thesis_params.recognition_features = robot::thesis_token_features();
      for (std::size_t k = next++; k < configs.size(); k = next++) {
        auto p = inference::make_predictor(configs[k].predictor, configs[k].config);
        full.reset(full.home()), large.reset(large.home());  // every cell starts from the same state
        auto& robot = configs[k].thesis_features ? thesis : ours;
        if (!robot) {
          if (configs[k].thesis_features) robot.emplace(full, thesis_knowledge, *p, thesis_params);
          else robot.emplace(full, knowledge, *p, params.robot);
        }
        runs[k] = answer_as_text(*robot, *p, configs[k].predictor, items, heard, full, large, params.vocabulary.language);
      }
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = configs.size();
    }
  };
  const unsigned n = std::max(1u, std::min<unsigned>(threads, unsigned(configs.size())));
  {
    std::vector<std::jthread> workers;
    for (unsigned t = 1; t < n; ++t) workers.emplace_back(work);
    work();
  }
  if (failure) std::rethrow_exception(failure);
  return runs;
}

std::string sweep_cell(double v) { return fmt::format("{:g}", v); }

}  // namespace

const std::vector<TokenTestItem>& token_test_items() {
  static const std::vector<TokenTestItem> items = {
      {1, 1, "touch a circle"},
      {2, 1, "touch a square"},
      {3, 1, "touch a yellow token"},
      {4, 1, "touch a red one"},
      {5, 1, "touch a green one"},
      {6, 1, "touch a black one"},
      {7, 1, "touch a white one"},
      {8, 2, "touch the yellow square"},
      {9, 2, "touch the black circle"},
      {10, 2, "touch the green circle"},
      {11, 2, "touch the white square"},
      {12, 3, "touch the small white circle"},
      {13, 3, "touch the large yellow square"},
      {14, 3, "touch the large green square"},
      {15, 3, "touch the small black circle"},
      {16, 4, "touch the red circle and the green square"},
      {17, 4, "touch the yellow square and the black square"},
      {18, 4, "touch the white square and the green circle"},
      {19, 4, "touch the white circle and the red circle"},
      {20, 5, "touch the large white circle and the small green square"},
      {21, 5, "touch the small black circle and the large yellow square"},
      {22, 5, "touch the large green square and the large red square"},
      {23, 5, "touch the large white square and the small green circle"},
      {24, 6, "put the red circle on the green square"},
      {25, 6, "touch the black circle with the red square"},
      {26, 6, "touch the black circle and the red square"},
      {27, 6, "touch the black circle or the red square"},
      {28, 6, "put the green square away from the yellow square"},
      {29, 6, "if there is a blue circle, touch the red square"},
      {30, 6, "put the green square next to the red circle"},
      {31, 6, "touch the squares slowly and the circles quickly"},
      {32, 6, "put the red circle between the yellow square and the green square"},
      {33, 6, "touch all the circles, except the green one"},
      {34, 6, "touch the red circle - no - the white square"},
      {35, 6, "instead of the white square, touch the yellow circle"},
      {36, 6, "in addition to touching the yellow circle, touch the black circle"},
  };
  return items;
}

std::string teaching_of(const sim::Token& token) { return "this is a " + join_words(sim::token_words(token)); }

std::filesystem::path relations_store_path(const std::filesystem::path& db) {
  return db.parent_path() / (db.stem().string() + "_relations" + db.extension().string());
}

sim::TabletopScene without_small_tokens(sim::TabletopScene scene) {
  std::erase_if(scene.tokens, [](const sim::Token& t) { return t.size == sim::TokenSize::small; });
  return scene;
}

void PersonWords::validate() const {
  const language::Language l = language::language_named(language);
  std::set<std::string> token_words, said;
  for (const auto& t : sim::token_test_layout(1).tokens)
    for (const auto& w : sim::token_words(t)) token_words.insert(w);
  token_words.insert("blue");  // item 29's
  for (const auto& [token, person] : words) {
    if (!token_words.count(token))
      throw InputError(fmt::format("vocabulary: '{}' is no word of the tokens (e.g. red, large, circle)", printable(token)));
    if (lowercase_words(person, "'") != std::vector<std::string>{person})
      throw InputError(fmt::format("vocabulary: the word for '{}', '{}', must be one lower-case word", token, printable(person)));
    if (language::reserved_word(person, language::default_relations(), l))
      throw InputError(fmt::format("vocabulary: the word for '{}', '{}', is a word of the commands in '{}'", token,
                                   person, l.name));
  }
  for (const auto& w : token_words)
    if (!said.insert(word(w)).second) throw InputError(fmt::format("vocabulary: two token words are said '{}'", word(w)));
}

std::string PersonWords::say(const std::string& english_command) const {
  return language::say_in(language::language_named(language), english_command, words);
}

PersonWords PersonWords::read(const std::filesystem::path& file) {
  return from_json(config::read_json_file(file), file.string());
}

speech::Voice repeat_voice(const speech::Voice& voice, int repeat, double slowdown) {
  speech::Voice v = voice;
  v.rate_wpm = std::max(80, int(std::lround(voice.rate_wpm * (1.0 - slowdown * repeat))));
  return v;
}

void TokenTestParams::validate() const {
  (void)sim::parse_world_kind(world);
  if (!(repeat_slowdown >= 0.0 && repeat_slowdown <= 0.3))
    throw InputError(fmt::format("token test: repeat_slowdown = {} must be in [0, 0.3]", repeat_slowdown));
  vocabulary.validate();
  enrollment.validate();
  if (grammar != "full" && grammar != "test" && grammar != "taught")
    throw InputError(fmt::format("token test: grammar = '{}' must be full, test or taught", printable(grammar)));
  if (speech && !language::language_named(vocabulary.language).is_english())
    throw InputError(fmt::format("token test: commands in '{}' are typed (speech is English): run without speech (--text)",
                                 vocabulary.language));
  if (items < 1 || items > int(token_test_items().size()))
    throw InputError(fmt::format("token test: items = {} must be in 1..{}", items, token_test_items().size()));
  inference::make_predictor(predictor, config);  // names an unknown predictor
  config.validate();
  robot.validate();
  if (!(show_distance_min_m >= 0.3 && show_distance_max_m <= 1.5 && show_distance_min_m <= show_distance_max_m))
    throw InputError(fmt::format("token test: show distances {}..{} m must lie within 0.3..1.5 m, min first",
                                 show_distance_min_m, show_distance_max_m));
  if (threads < 0 || threads > 64) throw InputError(fmt::format("token test: threads = {} must be in 0..64", threads));
  if (relation_demonstrations < 0 || relation_demonstrations > 20)
    throw InputError(fmt::format("token test: relation_demonstrations = {} must be in 0..20", relation_demonstrations));
  if (combinations < 0 || combinations > 500)
    throw InputError(fmt::format("token test: combinations = {} must be in 0..500", combinations));
  if ((items > kThesisItems || combinations > 0) && relation_demonstrations == 0 &&
      robot.relations.method == inference::RelationMethod::learnt)
    throw InputError("token test: part 6 with learnt relations needs relation_demonstrations >= 1 (or relations "
                     "method \"fixed\")");
  if (speech && voices.empty()) throw InputError("token test: speech needs at least one voice");
  for (const auto& v : voices) v.validate();
  auto positive = [](const std::vector<double>& v, const char* name, bool zero_ok) {
    for (const double x : v)
      if (!(std::isfinite(x) && (zero_ok ? x >= 0 : x > 0)))
        throw InputError(fmt::format("token test: {} value {} must be {}", name, x, zero_ok ? "non-negative" : "positive"));
  };
  positive(theta_mins, "theta_mins", true);
  positive(omega_maxs, "omega_maxs", false);
  positive(prior_scales, "prior_scales", false);
  positive(prior_weights, "prior_weights", false);
}

double TokenTestRun::score() const {
  double s = 0.0;
  for (const auto& a : answers) s += a.score;
  return s;
}

double TokenTestRun::acted_score() const {
  double s = 0.0;
  for (const auto& a : answers) s += a.item.acts() ? a.score : 0.0;
  return s;
}

std::string SweepTable::to_markdown(double of) const {
  std::string md = fmt::format("| {} \\ {} |", row_name, column_name);
  for (const double c : columns) md += " " + sweep_cell(c) + " |";
  md += "\n|---|";
  for (std::size_t c = 0; c < columns.size(); ++c) md += "---|";
  md += "\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    md += "| " + sweep_cell(rows[r]) + " |";
    for (std::size_t c = 0; c < columns.size(); ++c)
      md += score[r][c] == of ? fmt::format(" **{:g}** |", score[r][c]) : fmt::format(" {:g} |", score[r][c]);
    md += "\n";
  }
  return md;
}

namespace {

using Say = std::function<void(const std::string&)>;

// Training: each token but the small black circle, alone, at a random distance, in random order, named by the
// person and taught to `teacher`.
void train(const TokenTestParams& params, Person& person, robot::SimRobot& teacher, const sim::SimWorld& full,
           TokenTestResult& r, const Say& say) {
  std::optional<sim::SimWorld> shown;  // the training view of one token
  std::mt19937_64 rng(derive_seed(params.seed, "training"));
  std::vector<sim::Token> tokens = r.scene.tokens;
  if (params.show_blue)  // tokens the test table does not have (item 29 asks for a blue circle)
    for (const auto& [size, shape] : {std::pair{sim::TokenSize::large, sim::TokenShape::square},
                                      std::pair{sim::TokenSize::small, sim::TokenShape::disc}}) {
      sim::Token b;
      b.color = "blue", b.size = size, b.shape = shape;
      b.name = sim::default_token_name(b);
      tokens.push_back(b);
    }
  std::shuffle(tokens.begin(), tokens.end(), rng);
  vision::ImageSegmenter view_segmenter(  // for the report's crops
      params.robot.segmentation.value_or(sim::tabletop_segmentation(r.scene.world)));
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    if (never_shown(tokens[k])) continue;
    const sim::TabletopScene view = sim::showing_view(r.scene, tokens[k], derive_seed(derive_seed(params.seed, "training view"), k),
                                                      params.show_distance_min_m, params.show_distance_max_m, rng);
    const sim::Token& t = view.tokens.front();
    shown.reset();
    shown.emplace(view);
    // The test scene's calibration, carried to the camera's height here: the camera is the same.
    r.calibration_error_m = std::max(r.calibration_error_m, sim::carry_calibration_to(*shown, full));
    teacher.set_world(*shown);
    TokenTestTraining tr;
    tr.token = t.name;
    tr.distance_m = view.camera_height - sim::Token::kThickness;
    const std::string text = teaching_of(t);
    const auto [turn, heard] = person.command(text);
    tr.said = speech::words_of(person.said(text));
    tr.heard = speech::words_of(heard);
    tr.taught = turn.acted && turn.outcome.ok;
    const vision::Frame& frame = shown->render();
    const vision::ImageSegmentation s = view_segmenter.segment(frame);
    tr.view = thumbnail(frame.bgr, s.gaze ? s.objects[*s.gaze].box.boundingRect() : cv::Rect(0, 0, frame.bgr.cols, frame.bgr.rows), 96);
    r.training.push_back(std::move(tr));
    say(fmt::format("shown {} at {:.2f} m: {}", t.name, r.training.back().distance_m, turn.reply));
  }
}

// An item that acts (part 6, or a new combination), spoken, acted and examined; `run` gets the answer. Returns
// the command as heard.
std::string ask_acted(const TokenTestItem& item, Person& person, robot::SimRobot& robot, const sim::TabletopScene& six,
                      const sim::CameraCalibration& calibration, sim::SimWorld& rest, TokenTestRun& run, bool views,
                      const Say& say) {
  std::string as_heard;
  run.answers.push_back(detail::act_item(
      item,
      [&] {
        auto said = person.command(item.text);
        as_heard = said.second;
        return said;
      },
      robot, six, calibration, rest, views));
  const auto& a = run.answers.back();
  say(fmt::format("item {:2d} '{}': heard '{}', {} → score {:g}{}", item.number, item.text, a.heard, a.reply, a.score,
                  a.wrong.empty() ? "" : " (" + a.wrong + ")"));
  return as_heard;
}

// Test: items 1..N, spoken (or typed), confirmed, touched and scored, by `robot`, in the full scene or with the
// small tokens removed. Returns each command as heard ("" when never understood).
std::vector<std::string> ask(const std::vector<TokenTestItem>& items, Person& person, robot::SimRobot& robot,
                             sim::SimWorld& full, sim::SimWorld& large, const sim::TabletopScene& six, TokenTestResult& r,
                             const Say& say) {
  std::vector<std::string> heard;
  for (const auto& item : items) {
    if (item.acts()) {
      heard.push_back(ask_acted(item, person, robot, six, full.calibration(), large, r.ours, true, say));
      continue;
    }
    sim::SimWorld& world = item.small_removed() ? large : full;
    robot.set_world(world);
    const auto [turn, as_heard] = person.command(item.text);
    heard.push_back(as_heard);  // "" when never understood: the other predictors get nothing either
    r.ours.answers.push_back(score_item(robot, world.scene(), item, as_heard, turn.outcome, turn.acted));
    const auto& a = r.ours.answers.back();
    say(fmt::format("item {:2d} '{}': heard '{}', {} → score {:g}", item.number, item.text, as_heard, a.reply, a.score));
  }
  say(fmt::format("{}: {:g}/{}", r.ours.predictor, r.ours.score(), items.size()));
  return heard;
}

// On the same commands as heard: the thesis' enhanced predictor at its best parameters, on the thesis' five
// features of the same teachings, and Tables 7.5 / 7.6: Θ_min × ω_max for the enhanced predictor (those five
// features) and prior_scale × prior_weight for ris'.
void compare(const TokenTestParams& params, const grounding::SemanticPointCloud& trained,
             const grounding::SemanticPointCloud& relations, const std::vector<TokenTestItem>& all_items,
             const std::vector<std::string>& all_heard, const std::vector<TokenTestItem>& combinations,
             const std::vector<std::string>& combinations_heard, const sim::TabletopScene& six,
             const sim::CameraCalibration& full_calibration, TokenTestResult& r, const Say& say) {
  const grounding::SemanticPointCloud thesis_knowledge = robot::project(trained, robot::thesis_token_features());
  // Tables 7.5 and 7.6 are the thesis' items; part 6 is answered once, by the thesis' predictor, after them.
  std::vector<TokenTestItem> items;
  std::vector<std::string> heard;
  for (std::size_t k = 0; k < all_items.size(); ++k)
    if (!all_items[k].acts()) items.push_back(all_items[k]), heard.push_back(all_heard[k]);
  r.enhanced_sweep = {"Θ_min", "ω_max", params.theta_mins, params.omega_maxs, {}};
  r.ours_sweep = {"prior_scale", "prior_weight", params.prior_scales, params.prior_weights, {}};
  std::vector<SweepPoint> configs;
  // Row-major cells of a table, each the defaults with its row and column values set.
  auto grid = [&](const SweepTable& table, const std::string& name, bool thesis_features,
                  const std::function<void(inference::PredictorConfig&, double, double)>& set) {
    for (const double row : table.rows)
      for (const double column : table.columns) {
        inference::PredictorConfig c = params.config;
        set(c, row, column);
        configs.push_back({name, c, thesis_features});
      }
  };
  grid(r.enhanced_sweep, "enhanced", true, [](inference::PredictorConfig& c, double theta, double omega) {
    c.enhanced.theta_min = theta;
    c.enhanced.omega_max = omega;
  });
  grid(r.ours_sweep, "contextual", false, [](inference::PredictorConfig& c, double scale, double weight) {
    c.contextual.prior_scale = scale;
    c.contextual.prior_weight = weight;
  });
  // The thesis' run is its grid cell (added when the grid lacks the thesis' values).
  const std::size_t cells = configs.size();
  const auto thesis_cell = std::size_t(std::find_if(configs.begin(), configs.end(), [&](const SweepPoint& c) {
                                         return c.predictor == "enhanced" &&
                                                c.config.enhanced.theta_min == params.config.enhanced.theta_min &&
                                                c.config.enhanced.omega_max == params.config.enhanced.omega_max;
                                       }) - configs.begin());
  if (thesis_cell == cells) configs.push_back({"enhanced", params.config, true});
  const unsigned threads = params.threads ? unsigned(params.threads) : std::max(1u, std::thread::hardware_concurrency());
  say(fmt::format("the same commands as heard: the thesis' predictor and {} sweep cells on {} threads", cells, threads));
  const std::vector<TokenTestRun> runs = sweep(configs, trained, thesis_knowledge, params, threads, items, heard, r.scene,
                                                   full_calibration);
  r.thesis = runs[thesis_cell];
  r.thesis.predictor = fmt::format("enhanced (Θ_min {:g}, ω_max {:g}; the thesis' 5 features)",
                                   params.config.enhanced.theta_min, params.config.enhanced.omega_max);
  // Part 6 as heard, by the thesis' predictor on its five features, with the same relations.
  if (items.size() < all_items.size() || !combinations.empty()) {
    robot::SimRobotParams thesis_params = params.robot;
    thesis_params.features = thesis_params.recognition_features = robot::thesis_token_features();
    auto p = inference::make_predictor("enhanced", params.config);
    sim::SimWorld rest(without_small_tokens(r.scene));
    rest.set_calibration(full_calibration);
    robot::SimRobot thesis(rest, thesis_knowledge, *p, thesis_params);
    thesis.set_relation_knowledge(relations);
    dialogue::StateMachine machine(thesis, {.confirm = false, .language = params.vocabulary.language});
    auto answer = [&](const TokenTestItem& item, const std::string& heard) {
      return detail::act_item(item, [&] { return std::pair{machine.hear(heard), heard}; }, thesis, six,
                              full_calibration, rest, false);
    };
    for (std::size_t k = 0; k < all_items.size(); ++k)
      if (all_items[k].acts()) r.thesis.answers.push_back(answer(all_items[k], all_heard[k]));
    r.thesis_combinations.predictor = r.thesis.predictor;
    for (std::size_t k = 0; k < combinations.size(); ++k)
      r.thesis_combinations.answers.push_back(answer(combinations[k], combinations_heard[k]));
  }
  say(fmt::format("{}: {:g}/{}", r.thesis.predictor, r.thesis.score(), all_items.size()));
  if (!combinations.empty())
    say(fmt::format("{}, new combinations: {:g}/{}", r.thesis.predictor, r.thesis_combinations.score(), combinations.size()));
  std::size_t k = 0;
  for (auto* table : {&r.enhanced_sweep, &r.ours_sweep})
    for (std::size_t i = 0; i < table->rows.size(); ++i) {
      table->score.emplace_back();
      for (std::size_t j = 0; j < table->columns.size(); ++j) table->score.back().push_back(runs[k++].score());
    }
}

// Figures 7.13 and 7.15: the layout seen by the robot's camera, and the arm touching from the side.
void photograph(const TokenTestParams& params, sim::SimWorld& full, TokenTestResult& r) {
  r.scene_view = full.render().bgr.clone();
  const auto& target = *std::find_if(r.scene.tokens.begin(), r.scene.tokens.end(), never_shown);
  sim::TouchParams tp = params.robot.touch;
  tp.retract = false;
  full.touch(r.scene.token_top(target), tp);
  sim::OffscreenCamera side(full.model(), "side", r.scene.image_width, r.scene.image_height);
  vision::Frame f;
  side.render(full.model(), full.data(), f);
  r.side_view = f.bgr.clone();
  full.move_to(full.home());
}

// The tokens put away, the robot imagines the one it was never shown and draws it.
void imagine(Person& person, robot::SimRobot& robot, const sim::CameraCalibration& calibration, TokenTestResult& r,
             const Say& say) {
  sim::TabletopScene empty = r.scene;
  empty.tokens.clear();
  sim::SimWorld table(empty);
  table.set_calibration(calibration);
  robot.set_world(table);
  const auto [turn, as_heard] = person.command("imagine a small black circle");
  r.imagine_reply = turn.reply;
  if (robot.last_drawing()) r.imagined = *robot.last_drawing();
  if (robot.last_mental()) r.imagined_mental = *robot.last_mental();
  say(fmt::format("imagine '{}': {}", as_heard, turn.reply));
}

}  // namespace

TokenTestResult run_token_test(const TokenTestParams& params, const std::filesystem::path& db,
                               const std::function<void(const std::string&)>& progress) {
  params.validate();
  const auto start = Clock::now();
  const Say say = timed_progress(progress);
  TokenTestResult r;
  r.params = params;
  r.scene = sim::token_test_layout(params.seed);
  sim::put_in_world(r.scene, sim::parse_world_kind(params.world));
  if (!params.audio_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(params.audio_dir, ec);
    if (ec) throw InputError(fmt::format("token test: cannot create '{}': {}", params.audio_dir.string(), ec.message()));
  }
  grounding::Store store(db);
  if (!store.cloud().empty())
    throw InputError(fmt::format("token test: the store '{}' already holds {} teachings; the test starts from a fresh one",
                                 db.string(), store.cloud().pushes().size()));
  grounding::Store relation_store(relations_store_path(db));
  if (!relation_store.cloud().empty())
    throw InputError(fmt::format("token test: the store '{}' already holds {} relation teachings; the test starts from a "
                                 "fresh one", relations_store_path(db).string(), relation_store.cloud().pushes().size()));

  auto predictor = inference::make_predictor(params.predictor, params.config);
  sim::SimWorld full(r.scene), large(without_small_tokens(r.scene));
  if (r.scene.world != sim::WorldKind::ideal) say("calibrating the camera (hand-eye)");
  r.calibration_error_m = sim::calibrate_before_looking(full);
  large.set_calibration(full.calibration());  // the same camera
  robot::SimRobot teacher(full, store, *predictor, params.robot);  // learns during the training
  teacher.set_relation_store(relation_store);
  Forward acting{&teacher};
  dialogue::StateMachine machine(acting, {.confirm = params.confirm, .language = params.vocabulary.language});
  std::optional<dialogue::VoiceSession> voice;
  const ScratchModels scratch;
  if (params.speech) {
    dialogue::VoiceParams vp;
    // The grammar: "full" is ris listen's (its default vocabulary and every word known, four words a
    // description); "test" holds only what the person will say: the tokens' words, and the generic "token" and
    // "one" of items 3 to 7.
    if (params.grammar == "test") {  // nothing but the test's words: no new word is offered either
      vp.vocabulary = {"token", "one"};
      vp.max_description_words = 3;
      vp.new_words.enabled = false;
    }
    // "taught": the person's words are new to the robot, learned by voice (dialogue::NewWordParams).
    if (params.grammar != "taught") {
      for (const auto& t : r.scene.tokens)
        for (const auto& w : sim::token_words(t)) vp.vocabulary.push_back(params.vocabulary.word(w));
      if (params.show_blue) vp.vocabulary.push_back(params.vocabulary.word("blue"));
    }
    // The person enrolls first: the robot's words, never the person's own (those a "taught" robot must learn).
    std::vector<std::string> own;
    for (const auto& [token_word, person_word] : params.vocabulary.words) own.push_back(person_word);
    // ... nor the test's sentences: the teachings and the items, as the person says them.
    std::vector<std::string> said;
    for (const auto& t : r.scene.tokens) said.push_back(params.vocabulary.say(teaching_of(t)));
    for (int k = 0; k < params.items && k < int(token_test_items().size()); ++k)
      said.push_back(params.vocabulary.say(token_test_items()[std::size_t(k)].text));
    const speech::AdaptationResult enrolled =
        enroll_person(params.enrollment, params.voices, vp.vocabulary, said, own, scratch("person"), "token test");
    if (enrolled.utterances > 0) {
      vp.recognizer.model_dir = enrolled.model_dir.string();
      say(fmt::format("the person enrolled: {} prompts ({:.0f} s of speech), {} aligned, the model adapted by {}",
                      enrolled.utterances, enrolled.audio_seconds, enrolled.aligned, enrolled.method));
    }
    voice.emplace(machine, [&store] { return store.cloud().words(); }, vp);
  }
  Person person(params, machine, voice ? &*voice : nullptr, r);
  train(params, person, teacher, full, r, say);
  teacher.set_world(full);  // the training views are gone
  if ((params.items > kThesisItems || params.combinations > 0) && params.relation_demonstrations > 0)
    detail::train_relations(params, person, teacher, full, r, say);

  // The test is answered by a robot that knows what the training taught and learns nothing more (a misheard
  // "this is ..." changes nothing).
  const grounding::SemanticPointCloud trained = store.cloud(), relations = relation_store.cloud();
  robot::SimRobot robot(full, trained, *predictor, params.robot);
  robot.set_relation_knowledge(relations);
  acting.to = &robot;
  const std::vector<TokenTestItem> items(token_test_items().begin(), token_test_items().begin() + params.items);
  r.ours.predictor = predictor->name();
  const sim::TabletopScene six = detail::part6_scene(r.scene);  // part 6's table, the small tokens removed
  const std::vector<std::string> heard = ask(items, person, robot, full, large, six, r, say);
  // New commands from part 6's templates, asked the same way.
  const std::vector<TokenTestItem> combinations = part6_combinations(r.scene, params.combinations, params.seed);
  std::vector<std::string> combinations_heard;
  r.combinations.predictor = r.ours.predictor;
  for (const auto& item : combinations) {
    combinations_heard.push_back(ask_acted(item, person, robot, six, full.calibration(), large, r.combinations, true, say));
    if (TokenTestAnswer& a = r.combinations.answers.back(); a.score == 1.0) a.before.release(), a.after.release();  // only the wrong are shown
  }
  if (!combinations.empty())
    say(fmt::format("{}, new combinations: {:g}/{}", r.combinations.predictor, r.combinations.score(), combinations.size()));
  compare(params, trained, relations, items, heard, combinations, combinations_heard, six, full.calibration(), r, say);
  photograph(params, full, r);
  if (params.imagine) imagine(person, robot, full.calibration(), r, say);
  r.seconds = since(start);
  return r;
}

nlohmann::json TokenTestResult::to_json() const {
  auto run_json = [](const TokenTestRun& run) {
    nlohmann::json items = nlohmann::json::array();
    for (const auto& a : run.answers) {
      nlohmann::json touches = nlohmann::json::array();
      for (const auto& t : a.touches)
        touches.push_back({{"words", t.words}, {"predicted", t.predicted}, {"distance", t.distance}, {"first", t.first},
                           {"second", t.second}, {"first_right", t.first_right}, {"second_right", t.second_right}});
      nlohmann::json item = {{"item", a.item.number}, {"text", a.item.text}, {"heard", a.heard}, {"reply", a.reply},
                             {"score", a.score}};
      if (a.item.acts()) {
        item["done"] = a.done;
        if (!a.wrong.empty()) item["wrong"] = a.wrong;
        if (!a.wrong_again.empty()) item["wrong_again"] = a.wrong_again;
      } else {
        item["touches"] = touches;
      }
      items.push_back(item);
    }
    return nlohmann::json{{"predictor", run.predictor}, {"score", run.score()}, {"items", items}};
  };
  auto sweep_json = [](const SweepTable& s) {
    return nlohmann::json{{"rows", s.row_name}, {"columns", s.column_name}, {"row_values", s.rows},
                          {"column_values", s.columns}, {"score", s.score}};
  };
  nlohmann::json shown = nlohmann::json::array();
  for (const auto& t : training)
    shown.push_back({{"token", t.token}, {"said", t.said}, {"heard", t.heard}, {"taught", t.taught},
                     {"distance_m", t.distance_m}});
  nlohmann::json relations = nlohmann::json::array();
  for (const auto& d : relation_training)
    relations.push_back({{"relation", d.relation}, {"said", d.said}, {"heard", d.heard}, {"moved", d.moved},
                         {"references", d.references}, {"taught", d.taught}});
  nlohmann::json j = {{"seed", params.seed},
                      {"world", params.world},
                      {"calibration_error_m", calibration_error_m},
                      {"training", shown},
                      {"relation_training", relations},
                      {"speech", params.speech},
                      {"items", ours.answers.size()},
                      {"ours", run_json(ours)},
                      {"thesis", run_json(thesis)},
                      {"combinations", run_json(combinations)},
                      {"thesis_combinations", run_json(thesis_combinations)},
                      {"enhanced_sweep", sweep_json(enhanced_sweep)},
                      {"ours_sweep", sweep_json(ours_sweep)},
                      {"utterances", utterances},
                      {"repeats", repeats},
                      {"seconds", seconds}};
  if (params.speech && recognized_words > 0) {
    j["word_error_rate"] = double(word_errors) / recognized_words;
    j["real_time_factor"] = audio_seconds > 0 ? decode_seconds / audio_seconds : 0.0;
  }
  if (!imagine_reply.empty()) j["imagine_reply"] = imagine_reply;
  return j;
}

namespace {
double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double lowest_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }
}  // namespace

double TokenTestSeeds::median_ours() const { return median_of(ours); }
double TokenTestSeeds::median_thesis() const { return median_of(thesis); }
double TokenTestSeeds::lowest_ours() const { return lowest_of(ours); }
double TokenTestSeeds::lowest_thesis() const { return lowest_of(thesis); }
int TokenTestSeeds::total_words() const { return std::accumulate(words.begin(), words.end(), 0); }
int TokenTestSeeds::total_word_errors() const { return std::accumulate(word_errors.begin(), word_errors.end(), 0); }

nlohmann::json TokenTestSeeds::to_json() const {
  nlohmann::json per_seed = nlohmann::json::array();
  for (std::size_t k = 0; k < seeds.size(); ++k)
    per_seed.push_back({{"seed", seeds[k]}, {"ours", ours[k]}, {"thesis", thesis[k]}, {"ours_acted", ours_acted[k]},
                        {"thesis_acted", thesis_acted[k]}, {"ours_new", ours_new[k]}, {"thesis_new", thesis_new[k]},
                        {"seconds", seconds[k]}, {"word_errors", word_errors[k]}, {"words", words[k]}});
  return {{"seeds", per_seed},
          {"acted_items", acted},
          {"new_combinations", combinations},
          {"median_ours", median_ours()},
          {"median_thesis", median_thesis()},
          {"median_ours_acted", median_of(ours_acted)},
          {"lowest_ours_acted", lowest_of(ours_acted)},
          {"median_thesis_acted", median_of(thesis_acted)},
          {"ours_new", std::accumulate(ours_new.begin(), ours_new.end(), 0.0)},
          {"thesis_new", std::accumulate(thesis_new.begin(), thesis_new.end(), 0.0)}};
}

std::string TokenTestSeeds::to_markdown() const {
  // Columns for the acting items and the new combinations only when there were some.
  const std::string acted_head = acted ? fmt::format(" ris, the {} that act | thesis, the {} that act |", acted, acted) : "";
  const std::string new_head =
      combinations ? fmt::format(" ris, {} new | thesis, {} new |", combinations, combinations) : "";
  std::string md = fmt::format("## Over {} seeds\n\n| seed | {} ({}) | {} ({}) |{}{} words misheard |\n|---|---|---|{}{}---|\n",
                               seeds.size(), ours_name, items, thesis_name, items, acted_head, new_head,
                               acted ? "---|---|" : "", combinations ? "---|---|" : "");
  auto extra = [&](std::size_t k) {
    std::string e;
    if (acted) e += fmt::format(" {:g} | {:g} |", ours_acted[k], thesis_acted[k]);
    if (combinations) e += fmt::format(" {:g} | {:g} |", ours_new[k], thesis_new[k]);
    return e;
  };
  for (std::size_t k = 0; k < seeds.size(); ++k)
    md += fmt::format("| {} | {:g} | {:g} |{} {} |\n", seeds[k], ours[k], thesis[k], extra(k),
                      words[k] ? fmt::format("{}/{}", word_errors[k], words[k]) : "");
  auto summary = [&](const char* name, double (*f)(const std::vector<double>&)) {
    std::string e = fmt::format("| {} | {:g} | {:g} |", name, f(ours), f(thesis));
    if (acted) e += fmt::format(" {:g} | {:g} |", f(ours_acted), f(thesis_acted));
    if (combinations) e += fmt::format(" {:g} | {:g} |", f(ours_new), f(thesis_new));
    return e + " |\n";
  };
  md += summary("median", [](const std::vector<double>& v) { return median_of(v); });
  md += summary("lowest", [](const std::vector<double>& v) { return lowest_of(v); });
  if (combinations) {
    const double o = std::accumulate(ours_new.begin(), ours_new.end(), 0.0), t = std::accumulate(thesis_new.begin(), thesis_new.end(), 0.0);
    const double n = double(combinations) * double(seeds.size());
    md += fmt::format("\nNew combinations over all seeds: ris {:g}/{:g} ({:.1f} %), the thesis' {:g}/{:g} ({:.1f} %).\n", o, n,
                      100 * o / n, t, n, 100 * t / n);
  }
  if (total_words() > 0)
    md += fmt::format("\nSpeech over all seeds: {} word errors in {} words (WER {:.2f} %).\n", total_word_errors(),
                      total_words(), 100.0 * total_word_errors() / total_words());
  return md;
}

TokenTestSeeds run_token_test_seeds(const TokenTestParams& params, const std::vector<std::uint64_t>& seeds,
                                    const std::filesystem::path& first_db, const std::filesystem::path& scratch_dir,
                                    TokenTestResult& first, const std::function<void(const std::string&)>& progress) {
  if (seeds.empty()) throw InputError("token test: no seeds to run");
  TokenTestSeeds out;
  out.seeds = seeds;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    TokenTestParams p = params;
    p.seed = seeds[k];
    std::filesystem::path db = first_db;
    if (k > 0) {  // the sweeps, the audio and the drawing once, for the report's seed
      p.skip_sweeps();
      p.imagine = false;
      p.audio_dir.clear();
      db = scratch_dir / fmt::format("knowledge_seed{}.db", p.seed);
      grounding::remove_store(db);
      grounding::remove_store(relations_store_path(db));
    }
    if (progress && seeds.size() > 1) progress(fmt::format("seed {} ({}/{})", p.seed, k + 1, seeds.size()));
    TokenTestResult r = run_token_test(p, db, progress);
    if (k > 0) grounding::remove_store(db), grounding::remove_store(relations_store_path(db));
    out.ours.push_back(r.ours.score());
    out.thesis.push_back(r.thesis.score());
    out.ours_acted.push_back(r.ours.acted_score());
    out.thesis_acted.push_back(r.thesis.acted_score());
    out.ours_new.push_back(r.combinations.score());
    out.thesis_new.push_back(r.thesis_combinations.score());
    out.words.push_back(r.recognized_words);
    out.word_errors.push_back(r.word_errors);
    out.seconds.push_back(r.seconds);
    if (k == 0) {
      out.ours_name = r.ours.predictor;
      out.thesis_name = r.thesis.predictor;
      out.items = int(r.ours.answers.size());
      out.acted = int(std::count_if(r.ours.answers.begin(), r.ours.answers.end(), [](const TokenTestAnswer& a) { return a.item.acts(); }));
      out.combinations = int(r.combinations.answers.size());
      first = std::move(r);
    }
  }
  return out;
}

namespace {
// The acting answers of `run`: the command, what was heard and done, the score and the examiner's reasons.
std::string acted_table(const TokenTestRun& run) {
  std::string md = "| item | command | heard | done | score | examiner |\n|---|---|---|---|---|---|\n";
  for (const auto& a : run.answers) {
    if (!a.item.acts()) continue;
    std::string why = a.wrong.empty() ? "" : a.wrong + (a.score > 0 ? " (right the second time)" : "");
    if (!a.wrong_again.empty()) why += "; again: " + a.wrong_again;
    md += fmt::format("| {} | {} | {} | {} | {:g} | {} |\n", a.item.number, a.item.text, a.heard.empty() ? "(nothing)" : a.heard,
                      a.done.empty() ? "nothing" : fmt::format("{}", fmt::join(a.done, "; ")), a.score, why);
  }
  return md;
}
}  // namespace

std::vector<std::filesystem::path> write_token_test_report(const TokenTestResult& r, const std::filesystem::path& dir,
                                                           const std::string& seeds_markdown) {
  ReportFolder out(dir);
  const double of = double(r.ours.answers.size());
  out.image("scene.png", r.scene_view);
  if (!r.side_view.empty()) out.image("setup.png", r.side_view);
  // The training views, labelled with what was heard.
  std::vector<cv::Mat> rows, row;
  for (const auto& t : r.training) {
    cv::Mat cell(96 + 34, 150, CV_8UC3, cv::Scalar(255, 255, 255));
    t.view.copyTo(cell(cv::Rect((150 - 96) / 2, 0, 96, 96)));
    const std::vector<std::string> described(t.heard.begin() + std::min<std::ptrdiff_t>(3, std::ssize(t.heard)), t.heard.end());
    cv::putText(cell, join_words(described), {3, 112}, cv::FONT_HERSHEY_SIMPLEX, 0.36, t.taught ? cv::Scalar(0, 0, 0) : cv::Scalar(0, 0, 220), 1, cv::LINE_AA);
    cv::putText(cell, fmt::format("at {:.2f} m", t.distance_m), {3, 126}, cv::FONT_HERSHEY_SIMPLEX, 0.36, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
    row.push_back(cell);
    if (row.size() == 5) rows.push_back(hstack(row)), row.clear();
  }
  while (!row.empty() && row.size() < 5) row.push_back(cv::Mat(130, 150, CV_8UC3, cv::Scalar(255, 255, 255)));
  if (!row.empty()) rows.push_back(hstack(row));
  if (!rows.empty()) out.image("training.png", vstack(rows));
  if (r.imagined_mental) {
    // The mental image on a light background (a black token is drawn dark), the scan of the arm's drawing, and the
    // camera's view of the table.
    const int h = 240;
    std::vector<cv::Mat> panels;
    for (const cv::Mat* m : {&r.imagined_mental->image, r.imagined ? &r.imagined->capture : nullptr,
                             r.imagined ? &r.imagined->camera : nullptr}) {
      if (!m || m->empty()) continue;
      cv::Mat panel = m->clone(), mask;
      cv::inRange(panel, cv::Scalar(0, 0, 0), cv::Scalar(0, 0, 0), mask);  // the black canvas made light
      panel.setTo(cv::Scalar(235, 235, 235), mask);
      cv::resize(panel, panel, {std::max(1, panel.cols * h / std::max(1, panel.rows)), h}, 0, 0, cv::INTER_NEAREST);
      panels.push_back(panel);
    }
    if (!panels.empty()) out.image("imagined.png", hstack(panels));
  }

  std::string md = fmt::format("# The Token Test (thesis 7.5), seed {}, the {} world\n\n", r.params.seed, r.params.world);
  if (r.params.world != "ideal")
    md += fmt::format("The robot calibrated its camera (hand-eye) once, in the test scene, and carried the correction to "
                      "the camera's height in each training view; worst camera position error: {:.2f} mm.\n\n",
                      1000 * r.calibration_error_m);
  md += fmt::format("**ris ({}): {:g}/{:g}**; the thesis' {}: {:g}/{:g}. {} utterances{}; {:.1f} s.\n\n",
                    r.ours.predictor, r.ours.score(), of, r.thesis.predictor, r.thesis.score(), of, r.utterances,
                    r.params.speech ? " by espeak-ng → WAV → PocketSphinx → State Machine" : " as text", r.seconds);
  if (r.params.speech && r.recognized_words > 0)
    md += fmt::format("Speech: {} word errors in {} words (WER {:.2f} %), real-time factor {:.3f}; {} commands said "
                      "again after a wrong repetition or none.\n\n",
                      r.word_errors, r.recognized_words, 100.0 * r.word_errors / r.recognized_words,
                      r.audio_seconds > 0 ? r.decode_seconds / r.audio_seconds : 0.0, r.repeats);
  if (!seeds_markdown.empty()) md += seeds_markdown + "\n";
  md += "## The scene (Figure 7.13) and the setup (Figure 7.15)\n\n![scene](scene.png)\n\n";
  if (!r.side_view.empty()) md += "![setup](setup.png)\n\n";
  md += fmt::format("## Training\n\nEach token but the small black circle was shown once, alone, {:.2f} to {:.2f} m from the "
                    "camera, and described in three words. Features grounded: {}; recognized on: {} (the thesis' five; the shape features serve the imagination).\n\n"
                    "![training](training.png)\n\n",
                    r.params.show_distance_min_m, r.params.show_distance_max_m, fmt::join(r.params.robot.features, ", "),
                    fmt::join(r.params.robot.recognition_features, ", "));
  md += "| token | said | heard | distance [m] |\n|---|---|---|---|\n";
  for (const auto& t : r.training)
    md += fmt::format("| {} | {} | {} | {:.2f} |\n", t.token, join_words(t.said), t.taught ? join_words(t.heard) : "(not taught)", t.distance_m);
  if (!r.relation_training.empty()) {
    md += fmt::format("\n## Training the relations (part 6)\n\nEach relation shown {} times on a table of four large tokens of "
                      "its own: the person moved a token where the relation puts it and said so.\n\n"
                      "| said | heard | moved | taught |\n|---|---|---|---|\n",
                      r.params.relation_demonstrations);
    for (const auto& d : r.relation_training)
      md += fmt::format("| {} | {} | {} | {} |\n", d.said, d.heard.empty() ? "(nothing)" : d.heard, d.moved,
                        d.taught ? "yes" : "no: " + d.reply);
  }
  for (const TokenTestRun* run : {&r.ours, &r.thesis}) {
    if (run->answers.empty()) continue;
    md += fmt::format("\n## Test: {} ({:g}/{:g})\n\n", run->predictor, run->score(), of);
    md += "| item | part | command | heard | predicted | touched | second | score |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& a : run->answers) {
      if (a.item.acts()) continue;
      std::vector<std::string> predicted, first, second;
      for (const auto& t : a.touches) {
        predicted.push_back(t.predicted.empty() ? "—" : t.predicted);
        first.push_back((t.first.empty() ? "nothing" : t.first) + (t.first_right ? " ✓" : " ✗"));
        if (!t.second.empty() || !t.first_right) second.push_back(t.first_right ? "" : (t.second.empty() ? "nothing" : t.second) + (t.second_right ? " ✓" : " ✗"));
      }
      md += fmt::format("| {} | {}{} | {} | {} | {} | {} | {} | {:g} |\n", a.item.number, a.item.part,
                        a.item.small_removed() ? " (large only)" : "", a.item.text, a.heard.empty() ? "(nothing)" : a.heard,
                        fmt::join(predicted, " + "), fmt::join(first, " + "), fmt::join(second, " + "), a.score);
    }
    if (std::any_of(run->answers.begin(), run->answers.end(), [](const TokenTestAnswer& a) { return a.item.acts(); })) {
      md += "\nPart 6, scored by the examiner from the simulator (README, \"The Token Test's part 6\"):\n\n";
      md += acted_table(*run);
    }
  }
  for (const TokenTestRun* run : {&r.combinations, &r.thesis_combinations}) {
    if (run->answers.empty()) continue;
    md += fmt::format("\n## New combinations of part 6's templates: {} ({:g}/{})\n\nOther tokens in every slot, none of "
                      "them one of the 36 items; examined by the same rules.\n\n",
                      run->predictor, run->score(), run->answers.size());
    md += acted_table(*run);
  }
  // Part 6 at a glance: every item's before and after at a quarter size, labelled with its number and score.
  {
    std::vector<cv::Mat> cells, rows;
    for (const auto& a : r.ours.answers) {
      if (!a.item.acts() || a.before.empty() || a.after.empty()) continue;
      cv::Mat pair = hstack({a.before, a.after}), small;
      cv::resize(pair, small, {pair.cols / 4, pair.rows / 4}, 0, 0, cv::INTER_AREA);
      cv::Mat cell(small.rows + 18, small.cols, CV_8UC3, cv::Scalar(255, 255, 255));
      small.copyTo(cell(cv::Rect(0, 18, small.cols, small.rows)));
      cv::putText(cell, fmt::format("{}. {} ({:g})", a.item.number, a.item.text, a.score), {2, 13}, cv::FONT_HERSHEY_SIMPLEX,
                  0.3, a.score == 1.0 ? cv::Scalar(0, 0, 0) : cv::Scalar(0, 0, 200), 1, cv::LINE_AA);
      cells.push_back(cell);
      if (cells.size() == 2) rows.push_back(hstack(cells)), cells.clear();
    }
    if (!cells.empty()) cells.push_back(cv::Mat(cells[0].size(), CV_8UC3, cv::Scalar(255, 255, 255))), rows.push_back(hstack(cells));
    if (!rows.empty()) {
      cv::Mat sheet = vstack(rows);
      posterize(sheet);
      out.image("part6.png", sheet);
      md += "\n## Part 6 at a glance: each item before and after\n\n![part 6](part6.png)\n";
    }
  }
  // Part 6's items, and the new combinations the robot got wrong.
  std::vector<const TokenTestAnswer*> shown;
  for (const auto& a : r.ours.answers) shown.push_back(&a);
  for (const auto& a : r.combinations.answers)
    if (a.score < 1.0) shown.push_back(&a);
  for (const TokenTestAnswer* p : shown)
    if (const TokenTestAnswer& a = *p; a.item.acts() && !a.before.empty() && !a.after.empty()) {
      const std::string name = fmt::format("item{}.png", a.item.number);
      // At half size: averaging four pixels takes most of the sensor's noise, and the PNG is a tenth as large.
      cv::Mat both = hstack({a.before, a.after}), half;
      cv::resize(both, half, {both.cols / 2, both.rows / 2}, 0, 0, cv::INTER_AREA);
      out.image(name, half);
      md += fmt::format("\n### Item {}: {}\n\nBefore and after (the robot's camera): {}{}\n\n![item {}]({})\n", a.item.number,
                        a.item.text, a.reply, a.wrong.empty() ? "" : " (the examiner: " + a.wrong + ")", a.item.number, name);
    }
  if (!r.enhanced_sweep.rows.empty()) {
    md += fmt::format("\n## Tables 7.5 and 7.6: the enhanced predictor over Θ_min × ω_max (the thesis' 5 features; score of "
                      "{:g})\n\n", of);
    md += r.enhanced_sweep.to_markdown(of);
  }
  if (!r.ours_sweep.rows.empty()) {
    md += fmt::format("\n## ris' contextual predictor over prior_scale × prior_weight (score of {:g})\n\n", of);
    md += r.ours_sweep.to_markdown(of);
  }
  if (r.imagined_mental || !r.imagine_reply.empty()) {
    md += fmt::format("\n## The small black circle, never shown\n\n\"imagine a small black circle\": {}\n\n", r.imagine_reply);
    if (r.imagined_mental) {
      md += r.imagined ? "Mental image, the arm's drawing (scanned), and the camera's view of the table:\n\n"
                       : "Mental image (the arm could not draw it):\n\n";
      md += "![imagined](imagined.png)\n\n| feature | target | mental image |\n|---|---|---|\n";
      const auto& m = *r.imagined_mental;
      for (std::size_t i = 0; i < m.names.size(); ++i)
        md += fmt::format("| {} | {:.3f} | {} |\n", m.names[i], m.target[Eigen::Index(i)],
                          m.achieved.size() ? fmt::format("{:.3f}", m.achieved[Eigen::Index(i)]) : "—");
    }
  }
  out.text("report.md", md);
  out.text("token_test.json", r.to_json().dump(2) + "\n");
  return out.files();
}

}  // namespace ris::experiments
