#include "ris/experiments/touch_layouts.h"

#include <chrono>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/grounding/store.h"
#include "ris/inference/predictor_factory.h"
#include "ris/sim/hand_eye.h"
#include "ris/vision/image_features.h"

namespace ris::experiments {

void TouchLayoutsParams::validate() const {
  if (teach_layouts < 1 || teach_layouts > 100)
    throw InputError(fmt::format("touch layouts: teach_layouts = {} must be in 1..100", teach_layouts));
  if (ask_layouts < 1 || ask_layouts > 100)
    throw InputError(fmt::format("touch layouts: ask_layouts = {} must be in 1..100", ask_layouts));
  if (tokens < 1 || tokens > 12) throw InputError(fmt::format("touch layouts: tokens = {} must be in 1..12", tokens));
  (void)sim::parse_world_kind(world);
  robot.validate();
}

int TouchLayoutsResult::right() const {
  int n = 0;
  for (const auto& a : answers) n += a.right;
  return n;
}

nlohmann::json TouchLayoutsResult::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& a : answers)
    list.push_back({{"layout", a.layout}, {"token", a.token}, {"words", a.words}, {"touched", a.touched},
                    {"status", a.status}, {"right", a.right}, {"taught_kind", a.taught_kind}});
  return {{"params", params.to_json()}, {"taught", taught}, {"asked", answers.size()}, {"right", right()},
          {"calibration_error_m", calibration_error_m}, {"seconds", seconds}, {"answers", list}};
}

namespace {
// Layout k of a kind ("teach" or "ask"): its tokens, camera height, lighting and world drawn from the seed.
sim::TabletopScene layout(const TouchLayoutsParams& p, const char* kind, int k) {
  const std::uint64_t s = derive_seed(derive_seed(p.seed, kind), std::uint64_t(k));
  sim::TabletopScene scene = sim::random_token_layout(s, p.tokens, sim::randomize_view(sim::TabletopScene{}, s));
  sim::put_in_world(scene, sim::parse_world_kind(p.world));
  return scene;
}

}  // namespace

TouchLayoutsResult run_touch_layouts(const TouchLayoutsParams& params, const std::filesystem::path& dir,
                                     const std::function<void(const std::string&)>& progress) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  const auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  TouchLayoutsResult r;
  r.params = params;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("touch layouts: cannot make '{}': {}", dir.string(), ec.message()));
  const std::filesystem::path db = dir / "touch_layouts.db";
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + suffix, ec);

  std::set<std::string> taught_kinds;
  for (int k = 0; k < params.teach_layouts; ++k) {
    sim::SimWorld world(layout(params, "teach", k));
    r.calibration_error_m = std::max(r.calibration_error_m, sim::calibrate_before_looking(world));
    const robot::SceneTeaching t = robot::teach_scene(world, db, {fmt::format("touch layouts: teaching layout {}", k), "", ""});
    r.taught += int(t.taught());
    for (const auto& o : t.objects)
      if (o.push != 0) taught_kinds.insert(fmt::format("{}", fmt::join(o.words, " ")));
    say(fmt::format("taught layout {} of {}: {} of {} tokens", k + 1, params.teach_layouts, t.taught(), world.scene().tokens.size()));
  }

  grounding::Store store(db, {.create_if_missing = false, .read_only = true});
  auto predictor = inference::make_predictor(params.predictor);
  for (int k = 0; k < params.ask_layouts; ++k) {
    sim::SimWorld world(layout(params, "ask", k));
    r.calibration_error_m = std::max(r.calibration_error_m, sim::calibrate_before_looking(world));
    // As `ris sim touch` does: the robot grounds on the store's features and recognizes on the thesis' five.
    robot::SimRobotParams rp = params.robot;
    const robot::SimRobotParams for_store = robot::robot_for_store(store.cloud().schema());
    rp.features = for_store.features;
    rp.recognition_features = for_store.recognition_features;
    robot::SimRobot robot(world, store.cloud(), *predictor, rp);
    int right = 0;
    for (const sim::Token& t : world.scene().tokens) {
      TouchLayoutsAnswer a;
      a.layout = k;
      a.token = t.name;
      a.words = sim::token_words(t);
      a.taught_kind = taught_kinds.count(fmt::format("{}", fmt::join(a.words, " "))) > 0;
      const dialogue::Outcome outcome = robot.touch({a.words});
      if (!robot.last_touch().empty()) {
        const robot::TouchAttempt& attempt = robot.last_touch()[0];
        a.touched = attempt.touched;
        a.status = attempt.executed ? sim::to_string(attempt.touch.status) : "not executed";
      } else {
        a.status = "not understood: " + outcome.report;  // e.g. a word never taught
      }
      a.right = a.touched == t.name;
      right += a.right;
      r.answers.push_back(std::move(a));
    }
    say(fmt::format("asked layout {} of {}: {} of {} right", k + 1, params.ask_layouts, right, world.scene().tokens.size()));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<std::filesystem::path> write_touch_layouts_report(const TouchLayoutsResult& r, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::filesystem::path md = dir / "report.md";
  std::ofstream f(md);
  f << "# Touching across layouts\n\n";
  f << fmt::format("World: {}; predictor: {}; seed {}. Taught {} tokens from {} layouts, asked for every token of {} "
                   "other layouts: **{}/{} right** ({:.1f} %). Worst camera position error after calibration: {:.2f} mm. "
                   "{:.0f} s.\n\n",
                   r.params.world, r.params.predictor, r.params.seed, r.taught, r.params.teach_layouts, r.params.ask_layouts,
                   r.right(), r.answers.size(), r.answers.empty() ? 0.0 : 100.0 * r.right() / double(r.answers.size()),
                   1000 * r.calibration_error_m, r.seconds);
  f << "| layout | asked | words | touched | status | right | kind taught |\n|---|---|---|---|---|---|---|\n";
  for (const auto& a : r.answers)
    f << fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", a.layout, a.token, fmt::join(a.words, " "),
                     a.touched.empty() ? "–" : a.touched, a.status, a.right ? "yes" : "**no**", a.taught_kind ? "yes" : "no");
  if (!f) throw InputError(fmt::format("touch layouts: cannot write '{}'", md.string()));
  return {md};
}

}  // namespace ris::experiments
