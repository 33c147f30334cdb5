// End-to-end tests of ris sim render, teach, touch and draw.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/cli_fixture.h"

namespace {

using ::testing::HasSubstr;
using ris::test::Result;

class SimCli : public ris::test::Cli {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(SimCli, RendersColorDepthCloudAndTheSceneItSaw) {
  // The ideal world, whose depth is exact (the realistic one is the default: below).
  const Result r = ris("sim render random:2 --world ideal -o " + path("f.png") + " --depth " + path("d.png") +
                       " --cloud " + path("c.pcd") + " --overlay " + path("o.png") + " --save-scene " + path("s.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("6 objects seen"));
  const cv::Mat color = cv::imread(path("f.png"), cv::IMREAD_UNCHANGED), depth = cv::imread(path("d.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(color.size(), cv::Size(640, 480));
  ASSERT_EQ(depth.type(), CV_16UC1);
  const auto scene = nlohmann::json::parse(std::ifstream(path("s.json")));
  EXPECT_NEAR(depth.at<std::uint16_t>(10, 10), 1000 * scene["camera_height"].get<double>(), 1)
      << "the table, camera_height below the camera, in mm";
  EXPECT_NE(scene["camera_height"].get<double>(), 0.8) << "random:SEED draws the camera height";
  EXPECT_EQ(scene["world"], "ideal");
  // By default the realistic world: the robot calibrates first (saying so on stderr) and sees the same six.
  const Result real = ris("sim render random:2 -o " + path("r.png") + " --save-scene " + path("r.json"));
  ASSERT_EQ(real.code, 0) << real.out;
  EXPECT_THAT(real.out, HasSubstr("calibrated from"));
  EXPECT_THAT(real.out, HasSubstr("6 objects seen"));
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(path("r.json")))["world"], "realistic");
  EXPECT_GT(std::filesystem::file_size(path("c.pcd")), 100000u);
  // The saved scene renders the same objects, and --json reports them with the simulator's names.
  const Result j = ris("sim render " + path("s.json") + " -o " + path("g.png") + " --json");
  ASSERT_EQ(j.code, 0) << j.out;
  const auto seen = nlohmann::json::parse(j.out.substr(j.out.find('{')));
  ASSERT_EQ(seen["objects"].size(), 6u);
  EXPECT_THAT(seen["objects"][0]["name"].get<std::string>(), HasSubstr("_"));
  const Result side = ris("sim render " + path("s.json") + " --camera side -o " + path("side.png"));
  EXPECT_EQ(side.code, 0) << side.out;
  // The rendered colour and depth images through ris see's depth method: the same six objects.
  const std::string k = " --intrinsics 579.4112549695428,579.4112549695428,319.5,239.5";
  const Result see = ris("see " + path("f.png") + " --method depth --depth " + path("d.png") + k + " --json");
  ASSERT_EQ(see.code, 0) << see.out;
  EXPECT_EQ(nlohmann::json::parse(see.out)["objects"].size(), 6u);
  const Result no_depth = ris("see " + path("f.png") + " --method depth");
  EXPECT_EQ(no_depth.code, 1);
  EXPECT_THAT(no_depth.out, HasSubstr("--depth and --intrinsics"));
}

TEST_F(SimCli, TeachesTheTokensThenTouchesTheOneTheWordsDescribe) {
  ASSERT_EQ(ris("sim render random:5 -o " + path("f.png") + " --save-scene " + path("s.json")).code, 0);
  const Result taught = ris("sim teach " + path("s.json") + db() + " --json");
  ASSERT_EQ(taught.code, 0) << taught.out;
  const auto t = nlohmann::json::parse(taught.out.substr(taught.out.find('{')))["taught"];
  ASSERT_EQ(t.size(), 6u);
  // Touch each taught token by its words: the arm must touch that very token.
  for (const auto& item : {t[0], t[3]}) {
    std::string words;
    for (const auto& w : item["words"]) words += " " + w.get<std::string>();
    const Result r = ris("sim touch " + path("s.json") + words + db() + " --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
    EXPECT_EQ(j["status"], "done");
    EXPECT_EQ(j["touched"], item["name"]) << words;
  }
  // Recording the motion to a folder of frames, and the view after touching.
  std::string words;
  for (const auto& w : t[1]["words"]) words += " " + w.get<std::string>();
  const Result rec = ris("sim touch " + path("s.json") + words + db() + " --record " + path("frames") + " --fps 5 -o " + path("after.png"));
  ASSERT_EQ(rec.code, 0) << rec.out;
  EXPECT_THAT(rec.out, HasSubstr("frames recorded"));
  EXPECT_TRUE(std::filesystem::exists(path("frames/frame_00000.png")));
  EXPECT_TRUE(std::filesystem::exists(path("after.png")));
}

TEST_F(SimCli, DrawsWhatItImagines) {
  ASSERT_EQ(ris("experiment drawing --no-grid --comparison-seeds 0 --predictors contextual --out " + path("drawing")).code, 0);
  const Result r = ris("sim draw random:1 top blue --db " + path("drawing/drawing.db") + " -o " + path("blue.png") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("calibrated from")) << "the realistic world, by default";
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  for (const char* f : {"aspect_ratio", "rectangularity", "solidity"})
    EXPECT_LT(j["features"][f]["relative_error"].get<double>(), 0.10) << f;
  for (const char* f : {"blue.png", "blue_mental.png", "blue_camera.png"}) EXPECT_TRUE(std::filesystem::exists(path(f))) << f;
}

// The realistic world: the robot calibrates at start, teaches and touches; a saved calibration is taken as it is.
TEST_F(SimCli, CalibratesTheRealisticWorldThenTeachesAndTouchesInIt) {
  const Result cal = ris("sim calibrate random:7 -o " + path("cal.json") + " --json");
  ASSERT_EQ(cal.code, 0) << cal.out;
  const auto c = nlohmann::json::parse(cal.out);
  EXPECT_LT(c["translation_error_m"].get<double>(), 0.003);
  EXPECT_LT(c["rotation_error_deg"].get<double>(), 0.3);
  EXPECT_GT(c["nominal_translation_error_m"].get<double>(), 0.004);
  const Result taught = ris("sim teach random:7 --world realistic --calibration " + path("cal.json") + db() + " --json");
  ASSERT_EQ(taught.code, 0) << taught.out;
  EXPECT_THAT(taught.out, HasSubstr("the calibration in"));
  const auto t = nlohmann::json::parse(taught.out.substr(taught.out.find('{')))["taught"];
  ASSERT_EQ(t.size(), 6u);
  std::string words;
  for (const auto& w : t[2]["words"]) words += " " + w.get<std::string>();
  const Result r = ris("sim touch random:7" + words + " --world realistic" + db() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("calibrated from"));
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["status"], "done");
  EXPECT_EQ(j["touched"], t[2]["name"]) << words;
  EXPECT_TRUE(fails("sim render random:1 --world perfect -o " + path("f.png"), 2, {"--world"}));
  EXPECT_TRUE(fails("sim calibrate my_scene.json --seeds 1-2", 1, {"random or token-test"}));
  std::ofstream(path("bad_cal.json")) << R"({"intrinsics": {"fx": 500}})";
  EXPECT_TRUE(fails("sim render random:1 --calibration " + path("bad_cal.json") + " -o " + path("f.png"), 1, {"bad_cal.json", "robot_from_camera", "missing"}));
}

TEST_F(SimCli, BadScenesStoresAndFlagsAreExplained) {
  std::ofstream(path("bad.json")) << R"({"tokens": [{"name": "t", "colour": "purple", "x": 0, "y": 0}]})";
  Result r = ris("sim render " + path("bad.json") + " -o " + path("f.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("purple"));
  EXPECT_TRUE(fails("sim render random:x -o " + path("f.png"), 1, {"random:SEED"}));
  EXPECT_TRUE(fails("sim render random:1 -o " + path("f.jpg"), 1, {".png"}));
  EXPECT_TRUE(fails("sim touch random:1 red large circle --fps 5" + db(), 1, {"--fps applies to --record"}));
  r = ris("sim touch random:1 red large circle" + db());
  EXPECT_NE(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr("k.db"));
  // A store taught from the camera, asked for a word it never heard.
  ASSERT_EQ(ris("sim teach random:1" + db()).code, 0);
  EXPECT_TRUE(fails("sim touch random:1 purple circle" + db(), 1, {"purple"}));
  // A store not taught from images cannot be drawn from.
  ASSERT_EQ(ris("teach red -f 1,2 --db " + path("plain.db")).code, 0);
  EXPECT_TRUE(fails("sim draw random:1 red --db " + path("plain.db"), 1, {"image"}));
}

}  // namespace

namespace {

class ActionCli : public ris::test::Cli {};

// The defaults are a real robot's: the camera watches demonstrations and rollouts in the realistic world.
TEST_F(ActionCli, TeachesRecognizesAndExecutesActions) {
  const std::string lib = " --library " + (dir_ / "actions.json").string();
  for (const char* a : {"wax", "push"}) {
    const Result r = ris(std::string("action teach ") + a + " --demonstrate " + a + " --count 3" + lib);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("taught from 3 repetitions"));
  }
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir_ / "actions.json")).at("sensor"), "camera");
  const Result rec = ris("action recognize --demonstrate push --seed 77 --json" + lib);
  ASSERT_EQ(rec.code, 0) << rec.out;
  EXPECT_EQ(nlohmann::json::parse(rec.out)[0]["action"], "push");
  const Result ex = ris("action execute wax --evaluations 41 --threads 1 --json --out " + (dir_ / "exec").string() + lib);
  ASSERT_EQ(ex.code, 0) << ex.out;
  const auto j = nlohmann::json::parse(ex.out);
  EXPECT_LT(j["rms_m"][0].get<double>(), 0.02);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "exec" / "execution.png"));
  // A push: the finger moves a free box; its IK start is reported beside the search's winner.
  const Result push = ris("action execute push --handling pushed --evaluations 41 --threads 1 --json --out " +
                          (dir_ / "push").string() + lib);
  ASSERT_EQ(push.code, 0) << push.out;
  const auto pj = nlohmann::json::parse(push.out);
  EXPECT_LT(pj["rms_m"][0].get<double>(), 0.02);
  EXPECT_TRUE(pj.contains("ik_seed_rms_m"));
  EXPECT_EQ(pj["grip"], "") << "nothing is held in a push";
  // From the IK of the effect alone the finger slides over the box: the box stays behind the 12 cm push.
  const Result path = ris("action execute push --handling pushed --ik-start path --evaluations 41 --threads 1 --json --out " +
                          (dir_ / "path").string() + lib);
  ASSERT_EQ(path.code, 0) << path.out;
  EXPECT_GT(nlohmann::json::parse(path.out)["ik_seed_rms_m"][0].get<double>(), 0.03);
  const std::string truth = " --library " + (dir_ / "truth.json").string();
  const Result unwatched = ris("action teach wax --demonstrate wax --sensor ground-truth --world ideal" + truth);
  EXPECT_EQ(unwatched.code, 1) << unwatched.out;
  EXPECT_THAT(unwatched.out, HasSubstr("--world applies to demonstrations the camera watches"));
  const Result glued = ris("action execute push --handling glued" + lib);
  EXPECT_EQ(glued.code, 2) << glued.out;  // CLI11 refuses the value
  EXPECT_THAT(glued.out, HasSubstr("glued"));
  // Bad input: an unknown action, a missing library, demonstrations given twice, a corrupt trajectory file.
  Result bad = ris("action execute juggle" + lib);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.out, HasSubstr("'juggle'"));
  bad = ris("action recognize --demonstrate wax --library " + (dir_ / "none.json").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.out, HasSubstr("none.json"));
  std::ofstream(dir_ / "demo.json") << R"({"times": [0, 1, 1], "values": [[0, 0, 0, 0], [1, 1, 1, 0], [2, 2, 2, 0]]})";
  const std::string other = " --library " + (dir_ / "other.json").string();
  bad = ris("action teach slide " + (dir_ / "demo.json").string() + other);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.out, HasSubstr("demo.json"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "other.json")) << "a failed teach writes nothing";
  // A library keeps one way of measuring: files (unknown sensor) do not go into a camera library, and a
  // camera-taught library is not executed with the ground truth.
  std::ofstream(dir_ / "good.json") << R"({"times": [0, 1, 2], "values": [[0, 0, 0], [1, 1, 1], [2, 2, 2]]})";
  bad = ris("action teach slide " + (dir_ / "good.json").string() + lib);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.out, HasSubstr("camera sensor"));
  const Result files_ok = ris("action teach slide " + (dir_ / "good.json").string() + other);
  ASSERT_EQ(files_ok.code, 0) << files_ok.out;
  EXPECT_THAT(files_ok.out, HasSubstr("taught from 1 repetitions"));
  bad = ris("action execute wax --sensor ground-truth --evaluations 60" + lib);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.out, HasSubstr("--sensor camera"));
  bad = ris("action teach slide " + (dir_ / "demo.json").string() + " --demonstrate push" + lib);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.out, HasSubstr("exactly one"));
}

}  // namespace
