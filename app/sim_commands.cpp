// ris sim: the simulated world. render (the camera's RGB-D frame), teach (name the tokens a scene shows),
// touch (recognize, then touch) and draw (imagine, then draw on the table).
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common.h"
#include "scene_option.h"
#include "modules.h"
#include "ris/core/error.h"
#include "ris/experiments/drawing.h"
#include "ris/robot/sim_robot.h"
#include "ris/robot/arm_drawing.h"
#include "ris/sim/hand_eye.h"
#include "ris/sim/offscreen_camera.h"
#include "ris/sim/watching.h"
#include "ris/sim/world.h"
#include "ris/cloud/io.h"
#include "ris/vision/frame_recorder.h"
#include "ris/vision/image_features.h"
#include "ris/vision/overlay.h"
#include "vision_options.h"

namespace ris::app {

namespace {


// What the camera sees, each object labelled by the simulator's object there ("?" for none).
struct Perceived {
  robot::Perception seen;
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& t : seen.truth) n.push_back(t.empty() ? "?" : t);
    return n;
  }
};
// Calibrates a world that was just made (the realistic world, or a saved calibration), saying so on stderr.
void started(sim::SimWorld& world, const sim::WorldSetup& setup) {
  if (const std::string said = sim::calibrate_world(world, setup); !said.empty()) std::cerr << said << "\n";
}

Perceived perceive(sim::SimWorld& world) {
  vision::ImageSegmenter segmenter(sim::tabletop_segmentation(world.scene().world));
  return {robot::perceive(world, segmenter)};
}

struct RenderCmd {
  sim::WorldSetup world;
  std::string scene = "random:1";
  std::string out = "frame.png";
  std::string depth, cloud, overlay, save_scene;
  std::string camera = "rgbd";
  std::uint64_t view_seed = 0;
  bool json = false;
};

struct TeachCmd {
  sim::WorldSetup world;
  StoreArgs store;
  std::string scene = "random:1";
  bool json = false;
};

struct TouchCmd {
  sim::WorldSetup world;
  StoreArgs store;
  PredictArgs predict;
  std::string scene;
  std::vector<std::string> words;
  std::string out, record;
  double fps = 25.0;
  bool view = false;
  bool json = false;
};

struct DrawCmd {
  sim::WorldSetup world;
  StoreArgs store;
  PredictArgs predict;
  std::string scene;
  std::vector<std::string> words;
  std::string out = "drawing.png";
  std::string record;
  double fps = 25.0;
  bool view = false;
  std::uint64_t seed = 1;
  std::vector<double> sheet = {0.0, 0.05, 0.2, 0.2};
  bool json = false;
};

void register_render(CLI::App& sim) {
  auto a = std::make_shared<RenderCmd>();
  CLI::App* c = sim.add_subcommand("render", "Render the simulated RGB-D camera: colour, depth and point cloud");
  c->add_option("scene", a->scene, kSceneHelp)->capture_default_str();
  add_world_options(*c, a->world);
  c->add_option("-o,--out", a->out, "Colour image (PNG)")->capture_default_str();
  c->add_option("--depth", a->depth, "Also write the depth as a 16-bit PNG in millimetres");
  c->add_option("--cloud", a->cloud, "Also write the point cloud (PCD, camera frame, coloured)");
  c->add_option("--overlay", a->overlay, "Also write the perceived objects over the image (PNG)");
  c->add_option("--camera", a->camera, "rgbd (the robot's) or side (a view for figures)")
      ->check(CLI::IsMember({"rgbd", "side"}))
      ->capture_default_str();
  c->add_option("--view-seed", a->view_seed, "Randomize the camera height and the lighting with this seed (0: as the scene says)");
  c->add_option("--save-scene", a->save_scene, "Write the scene as JSON (to edit and reuse)");
  c->add_flag("--json", a->json, "Print the perceived objects as JSON");
  c->callback([a] {
    sim::TabletopScene scene = sim::setup_scene(a->scene, a->world);
    if (a->view_seed) scene = sim::randomize_view(scene, a->view_seed);
    require_png(a->out, "-o");
    if (!a->depth.empty()) require_png(a->depth, "--depth");
    if (!a->overlay.empty()) require_png(a->overlay, "--overlay");
    sim::SimWorld world(scene);
    started(world, a->world);
    vision::Frame frame;
    if (a->camera == "rgbd") {
      frame = world.render();
    } else {
      sim::OffscreenCamera side(world.model(), a->camera, scene.image_width, scene.image_height);
      side.render(world.model(), world.data(), frame);
    }
    vision::write_image(a->out, frame.bgr);
    if (!a->depth.empty()) vision::write_depth_png(a->depth, frame.depth);
    if (!a->cloud.empty()) cloud::save_pcd(a->cloud, cloud::cloud_from_depth(frame.depth, *frame.intrinsics, frame.bgr));
    if (!a->save_scene.empty()) {
      std::ofstream f(a->save_scene);
      if (!(f << scene.to_json().dump(2) << "\n")) throw InputError("cannot write '" + a->save_scene + "'");
    }
    const Perceived perceived = a->camera == "rgbd" ? perceive(world) : Perceived{};
    const vision::ImageSegmentation& seen = perceived.seen.seg;
    const std::vector<std::string> names = perceived.names();
    if (!a->overlay.empty()) vision::write_image(a->overlay, vision::draw_overlay(frame.bgr, seen, names, seen.gaze));
    if (a->json) {
      nlohmann::json j = vision::to_json(seen);
      for (std::size_t i = 0; i < names.size(); ++i) j["objects"][i]["name"] = names[i];
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("{}: {}x{} from the '{}' camera; {} objects seen", a->out, frame.bgr.cols, frame.bgr.rows,
                             a->camera, seen.objects.size());
    if (!a->depth.empty()) std::cout << "; depth " << a->depth;
    if (!a->cloud.empty()) std::cout << "; cloud " << a->cloud;
    std::cout << "\n";
    for (std::size_t i = 0; i < seen.objects.size(); ++i) {
      const auto& o = seen.objects[i];
      std::cout << fmt::format("  {:<20} at ({:.3f}, {:.3f}, {:.3f}) m\n", names[i], o.robot->x(), o.robot->y(), o.robot->z());
    }
  });
}

void register_teach(CLI::App& sim) {
  auto a = std::make_shared<TeachCmd>();
  CLI::App* c = sim.add_subcommand("teach", "Name every object a scene shows from the camera's view (tokens: colour, size, "
                                            "shape; boxes: colour box; markers: colour ball)");
  add_db_option(*c, a->store);
  c->add_option("scene", a->scene, kSceneHelp)->capture_default_str();
  add_world_options(*c, a->world);
  c->add_flag("--json", a->json, "Print what was taught as JSON");
  c->callback([a] {
    sim::SimWorld world(sim::setup_scene(a->scene, a->world));
    started(world, a->world);
    const robot::SceneTeaching taught = robot::teach_scene(world, a->store.db, {"ris sim teach " + a->scene, "", ""});
    nlohmann::json listed = nlohmann::json::array();
    for (std::size_t i = 0; i < taught.objects.size(); ++i) {
      const auto& o = taught.objects[i];
      if (o.push == 0) {
        std::cerr << fmt::format("warning: object {} seen at ({:.3f}, {:.3f}) m matches no object of the scene; not taught\n",
                                 i, o.position.x(), o.position.y());
        continue;
      }
      listed.push_back({{"name", o.name}, {"words", o.words}});
      if (!a->json) std::cout << fmt::format("this is a {}\n", fmt::join(o.words, " "));
    }
    if (a->json) std::cout << nlohmann::json{{"db", a->store.db}, {"taught", listed}}.dump(2) << "\n";
    else std::cout << fmt::format("{} objects taught to {}\n", taught.taught(), a->store.db);
  });
}

void register_touch(CLI::App& sim) {
  auto a = std::make_shared<TouchCmd>();
  CLI::App* c = sim.add_subcommand("touch", "Recognize the object the words describe, then touch it with the arm");
  add_db_option(*c, a->store);
  add_predict_options(*c, a->predict);
  c->add_option("scene", a->scene, kSceneHelp)->required();
  c->add_option("words", a->words, "What to touch, e.g. red large circle")->required();
  add_world_options(*c, a->world);
  c->add_option("-o,--out", a->out, "Write the camera's view after touching (PNG)");
  c->add_option("--record", a->record, "Record the arm's motion: a folder of PNG frames, or a .mp4/.avi video");
  c->add_option("--fps", a->fps, "Frames per simulated second for --record")->capture_default_str();
  c->add_flag("--view", a->view, "Watch in a window (needs a display), in real time");
  c->add_flag("--json", a->json, "Print the ranking and the touch as JSON");
  c->callback([a, c] {
    if (!a->out.empty()) require_png(a->out, "-o");
    if (c->count("--fps") && a->record.empty()) throw InputError("ris sim touch: --fps applies to --record");
    grounding::Store store(a->store.db, {.create_if_missing = false, .read_only = true});
    if (store.empty()) throw InputError("ris sim touch: the store '" + a->store.db + "' is empty");
    sim::SimWorld world(sim::setup_scene(a->scene, a->world));
    started(world, a->world);
    // The robot that recognizes and touches, on the store's image features.
    const robot::SimRobotParams rp = robot::robot_for_store(store.cloud().schema());
    auto predictor = make_predictor(a->predict);
    robot::SimRobot robot(world, store.cloud(), *predictor, rp);
    sim::Watching rec(world, {a->record, a->fps, a->view});
    const dialogue::Outcome outcome = robot.touch({a->words});
    rec.finish();
    if (robot.last_touch().empty() || !robot.last_touch()[0].executed)  // it could not tell what to touch
      throw InputError("ris sim touch: " + outcome.report);
    const robot::TouchAttempt& attempt = robot.last_touch()[0];
    const sim::TouchResult& t = attempt.touch;
    if (!a->out.empty()) vision::write_image(a->out, world.render().bgr);
    std::vector<std::string> names;
    for (const auto& n : attempt.perception.truth) names.push_back(n.empty() ? "?" : n);
    const std::string touched = t.contact ? t.contact->geom : "";
    const auto& best = attempt.ranking.matches[0];
    if (a->json) {
      nlohmann::json ranked = nlohmann::json::array();
      for (const auto& m : attempt.ranking.matches) ranked.push_back({{"name", names[m.index]}, {"distance", m.distance}});
      nlohmann::json j = {{"words", a->words}, {"ranking", ranked}, {"status", sim::to_string(t.status)},
                          {"touched", touched}, {"message", t.message}};
      if (t.contact) j["contact"] = {t.contact->position.x(), t.contact->position.y(), t.contact->position.z()};
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << fmt::format("'{}' → {} (distance {:.3f}{})\n", fmt::join(a->words, " "), names[best.index], best.distance,
                               attempt.prediction.low_confidence ? ", low confidence" : "");
      if (t.status == sim::ActionStatus::done)
        std::cout << fmt::format("touched {} at ({:.3f}, {:.3f}, {:.3f}) m, {:.1f} mm from the aimed point{}\n", touched,
                                 t.contact->position.x(), t.contact->position.y(), t.contact->position.z(),
                                 1000 * t.miss_m, rec.summary());
      else
        std::cout << fmt::format("touch {}: {}{}\n", sim::to_string(t.status), t.message, rec.summary());
    }
    std::cout << std::flush;
    rec.hold();
    if (t.status != sim::ActionStatus::done) throw InputError("ris sim touch: " + sim::to_string(t.status) + ": " + t.message);
  });
}

void register_draw(CLI::App& sim) {
  auto a = std::make_shared<DrawCmd>();
  CLI::App* c = sim.add_subcommand("draw", "Imagine the object the words describe, then draw it on the table");
  add_db_option(*c, a->store);
  add_predict_options(*c, a->predict);
  c->add_option("scene", a->scene, kSceneHelp)->required();
  c->add_option("words", a->words, "What to draw, e.g. top blue")->required();
  add_world_options(*c, a->world);
  c->add_option("-o,--out", a->out, "The scan of the drawing (PNG); _mental.png and _camera.png go next to it")
      ->capture_default_str();
  c->add_option("--sheet", a->sheet, "Sheet on the table: centre x,y and width,height [m]")->delimiter(',')->expected(4);
  c->add_option("--seed", a->seed, "Seed of the imagination")->capture_default_str();
  c->add_option("--record", a->record, "Record the arm's motion: a folder of PNG frames, or a .mp4/.avi video");
  c->add_option("--fps", a->fps, "Frames per simulated second for --record")->capture_default_str();
  c->add_flag("--view", a->view, "Watch in a window (needs a display), in real time");
  c->add_flag("--json", a->json, "Print the shape comparison as JSON");
  c->callback([a, c] {
    require_png(a->out, "-o");
    if (c->count("--fps") && a->record.empty()) throw InputError("ris sim draw: --fps applies to --record");
    grounding::Store store(a->store.db, {.create_if_missing = false, .read_only = true});
    if (store.empty()) throw InputError("ris sim draw: the store '" + a->store.db + "' is empty");
    const auto [width, height] = vision::image_canvas(store.schema(), "ris sim draw");
    robot::ArmDrawingParams params;
    params.sheet = {a->sheet[0], a->sheet[1], a->sheet[2], a->sheet[3]};
    params.validate();
    reconstruction::ReconstructionParams rp;
    rp.seed = a->seed;
    auto predictor = make_predictor(a->predict);
    const auto imagined = experiments::imagine_query(store.cloud_of(a->words), a->words, *predictor, width, height, rp);
    sim::SimWorld world(sim::setup_scene(a->scene, a->world));
    started(world, a->world);
    sim::Watching rec(world, {a->record, a->fps, a->view});
    const robot::ArmDrawing q = robot::draw_mental_model(world, imagined.result, params);
    rec.finish();
    const std::filesystem::path out(a->out);
    const std::string stem = (out.parent_path() / out.stem()).string();
    vision::write_image(a->out, q.capture);
    vision::write_image(stem + "_mental.png", q.mental.image);
    vision::write_image(stem + "_camera.png", q.camera);
    if (a->json) {
      nlohmann::json f = nlohmann::json::object();
      for (std::size_t i = 0; i < 3; ++i)
        f[robot::drawn_shape_features()[i]] = {{"mental", q.mental_shape[Eigen::Index(i)]},
                                                     {"drawn", q.drawn_shape[Eigen::Index(i)]},
                                                     {"relative_error", q.relative_error[Eigen::Index(i)]}};
      std::cout << nlohmann::json{{"words", a->words}, {"features", f}, {"simulated_s", q.drawn.duration_s},
                                  {"capture", a->out}}
                       .dump(2)
                << "\n" << std::flush;
      rec.hold();
      return;
    }
    std::cout << fmt::format("drew '{}' in {:.1f} s of simulated time{}\n", fmt::join(a->words, " "), q.drawn.duration_s,
                             rec.summary());
    for (std::size_t i = 0; i < 3; ++i)
      std::cout << fmt::format("  {:<16} mental {:.3f}  drawn {:.3f}  ({:+.1f} %)\n", robot::drawn_shape_features()[i],
                               q.mental_shape[Eigen::Index(i)], q.drawn_shape[Eigen::Index(i)],
                               100 * (q.drawn_shape[Eigen::Index(i)] / q.mental_shape[Eigen::Index(i)] - 1));
    std::cout << fmt::format("scan {}, mental model {}_mental.png, camera view {}_camera.png\n", a->out, stem, stem)
              << std::flush;
    rec.hold();
  });
}

struct CalibrateCmd {
  std::string scene = "random:1";
  sim::WorldSetup world;
  std::string out;
  std::string seeds;
  bool json = false;
};

void register_calibrate(CLI::App& sim) {
  auto a = std::make_shared<CalibrateCmd>();
  a->world.world = "realistic";
  CLI::App* c = sim.add_subcommand(
      "calibrate", "Hand-eye calibration: the arm shows a marker to the camera at many postures and ris solves for the "
                   "camera's pose and intrinsics and the encoders' offsets");
  c->add_option("scene", a->scene, kSceneHelp)->capture_default_str();
  c->add_option("--world", a->world.world, "The world whose camera to calibrate: realistic or ideal")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  c->add_option("-o,--out", a->out, "Write the calibration (JSON) for --calibration");
  c->add_option("--seeds", a->seeds, "Calibrate the worlds of these seeds (e.g. 1-10) of the scene's kind (random or "
                                     "token-test) and print each and the worst");
  c->add_flag("--json", a->json, "Print the result as JSON");
  c->callback([a] {
    if (!a->seeds.empty()) {
      if (!a->out.empty()) throw InputError("ris sim calibrate: -o writes one calibration; not with --seeds");
      const std::string kind = a->scene.substr(0, a->scene.find(':'));
      if (kind != "random" && kind != "token-test")
        throw InputError("ris sim calibrate: --seeds needs a scene of a kind, random or token-test, got '" + a->scene + "'");
      nlohmann::json all = nlohmann::json::array();
      double worst_t = 0, worst_r = 0;
      for (const std::uint64_t seed : parse_seeds(a->seeds)) {
        const sim::HandEyeResult r =
            sim::calibrate_hand_eye(sim::setup_scene(fmt::format("{}:{}", kind, seed), a->world), a->world.hand_eye);
        worst_t = std::max(worst_t, r.translation_error_m);
        worst_r = std::max(worst_r, r.rotation_error_deg);
        nlohmann::json j = r.to_json();
        j["seed"] = seed;
        j.erase("calibration");
        all.push_back(j);
        if (!a->json)
          std::cout << fmt::format("seed {}: camera {:.2f} mm, {:.3f} deg (nominal {:.2f} mm, {:.3f} deg); {} views, "
                                   "{:.2f} px; focal {:.2f} px, principal point {:.2f} px, encoders {:.3f} deg\n",
                                   seed, 1000 * r.translation_error_m, r.rotation_error_deg, 1000 * r.nominal_translation_error_m,
                                   r.nominal_rotation_error_deg, r.views.size(), r.rms_px, r.focal_error_px,
                                   r.principal_point_error_px, r.encoder_error_deg)
                    << std::flush;
      }
      if (a->json) std::cout << nlohmann::json{{"seeds", all}, {"worst_translation_m", worst_t}, {"worst_rotation_deg", worst_r}}.dump(2) << "\n";
      else std::cout << fmt::format("worst: {:.2f} mm, {:.3f} deg\n", 1000 * worst_t, worst_r);
      return;
    }
    const sim::TabletopScene scene = sim::setup_scene(a->scene, a->world);
    const sim::HandEyeResult r = sim::calibrate_hand_eye(scene, a->world.hand_eye);
    if (!a->out.empty()) sim::write_calibration(a->out, r.calibration);
    if (a->json) {
      std::cout << r.to_json().dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("{} views of the marker from {} postures ({} partly hidden, {} dropped by the fit), {:.1f} s\n",
                             r.views.size(), r.postures_tried, r.partly_hidden, r.rejected, r.seconds);
    std::cout << fmt::format("reprojection error {:.2f} px (with the nominal values {:.2f} px)\n", r.rms_px, r.nominal_rms_px);
    std::cout << fmt::format("against the simulator's truth: camera {:.2f} mm, {:.3f} deg (nominal {:.2f} mm, {:.3f} deg); "
                             "focal length {:.2f} px, principal point {:.2f} px, encoders {:.3f} deg\n",
                             1000 * r.translation_error_m, r.rotation_error_deg, 1000 * r.nominal_translation_error_m,
                             r.nominal_rotation_error_deg, r.focal_error_px, r.principal_point_error_px, r.encoder_error_deg);
    if (!a->out.empty()) std::cout << "calibration written to " << a->out << " (use it with --calibration)\n";
  });
}

}  // namespace

void register_sim_commands(CLI::App& app) {
  CLI::App* sim = app.add_subcommand("sim", "The simulated world: camera, arm, touching and drawing (MuJoCo)");
  sim->require_subcommand(1);
  register_render(*sim);
  register_teach(*sim);
  register_touch(*sim);
  register_draw(*sim);
  register_calibrate(*sim);
}

}  // namespace ris::app

RIS_CLI_MODULE(ris::app::register_sim_commands)
