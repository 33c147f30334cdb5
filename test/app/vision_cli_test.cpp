// End-to-end tests of ris see, teach --image and recognize --image on synthetic images.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "support/cli_fixture.h"
#include "support/synthetic_images.h"

namespace {

using ::testing::HasSubstr;
using ris::test::Result;

const cv::Scalar kRed(40, 40, 210), kBlue(210, 90, 40), kTable(235, 235, 235);
// Every saturated object on the white table, whatever its hue.
const std::string kSeg = " --method hsv --hue 0,360 --min-saturation 80";

class VisionCli : public ris::test::Cli {
 protected:
  std::string image(const std::string& name, const cv::Mat& img) const {
    const std::string path = (dir_ / name).string();
    EXPECT_TRUE(cv::imwrite(path, img));
    return path;
  }
  // One object at the centre of the gaze, and a distractor in a corner.
  std::string teaching_image(const std::string& name, bool red, bool large, bool round) const {
    cv::Mat img(240, 320, CV_8UC3, kTable);
    const cv::Scalar c = red ? kRed : kBlue;
    const double size = large ? 80.0 : 30.0;
    if (round) ris::test::draw_disc(img, 160, 120, size / 2, c);
    else ris::test::draw_rect(img, 160, 120, size, size, 0, c);
    ris::test::draw_disc(img, 30, 30, 12, red ? kBlue : kRed);
    return image(name, img);
  }
  static std::vector<nlohmann::json> json_lines(const std::string& out) {
    std::vector<nlohmann::json> lines;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line[0] == '{') lines.push_back(nlohmann::json::parse(line));
    return lines;
  }
};

TEST_F(VisionCli, SeeReportsObjectsAsTextJsonAndOverlay) {
  cv::Mat img(240, 320, CV_8UC3, kTable);
  ris::test::draw_disc(img, 160, 120, 30, kBlue);
  ris::test::draw_rect(img, 250, 60, 60, 30, 30, kRed);
  ris::test::draw_disc(img, 5, 200, 20, kRed);  // cut by the border
  const std::string path = image("scene.png", img);
  const Result text = ris("see " + path + kSeg + " --overlay " + (dir_ / "ov.png").string());
  ASSERT_EQ(text.code, 0) << text.out;
  EXPECT_THAT(text.out, HasSubstr("3 object(s)"));
  EXPECT_THAT(text.out, HasSubstr("gaze"));
  EXPECT_THAT(text.out, HasSubstr("border"));
  const cv::Mat ov = cv::imread((dir_ / "ov.png").string());
  ASSERT_FALSE(ov.empty());
  EXPECT_EQ(ov.size(), img.size());
  EXPECT_NE(cv::norm(ov, img, cv::NORM_L1), 0.0);  // something was drawn

  const Result json = ris("see " + path + kSeg + " --json");
  ASSERT_EQ(json.code, 0) << json.out;
  const auto lines = json_lines(json.out);
  ASSERT_EQ(lines.size(), 1u);
  const auto& objects = lines[0]["objects"];
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_EQ(lines[0]["gaze"], 0);
  EXPECT_NEAR(objects[0]["features"]["centroid_x"].get<double>(), 160.0, 0.1);
  EXPECT_NEAR(objects[0]["features"]["h_mean"].get<double>(), 240.0 - 60.0 * 50 / 170, 1e-6);
  EXPECT_EQ(objects[0]["features"].size(), 24u);
  int border = 0;
  for (const auto& o : objects) border += o["touches_border"].get<bool>();
  EXPECT_EQ(border, 1);

  // The same from a parameter file; flags override it; a typo in it is named.
  std::ofstream((dir_ / "seg.json").string()) << R"({"method": "hsv", "hsv": {"lo_deg": 0, "hi_deg": 360, "min_saturation": 80}})";
  const Result file = ris("see " + path + " --seg-config " + (dir_ / "seg.json").string());
  EXPECT_THAT(file.out, HasSubstr("3 object(s)"));
  const Result only_largest = ris("see " + path + " --seg-config " + (dir_ / "seg.json").string() + " --max-objects 1");
  EXPECT_THAT(only_largest.out, HasSubstr("1 object(s)"));
  std::ofstream((dir_ / "typo.json").string()) << R"({"methd": "hsv"})";
  const Result typo = ris("see " + path + " --seg-config " + (dir_ / "typo.json").string());
  EXPECT_EQ(typo.code, 1);
  EXPECT_THAT(typo.out, HasSubstr("unknown field 'methd'"));
}

TEST_F(VisionCli, SeeReadsFoldersAndVideosFrameByFrame) {
  std::filesystem::create_directories(dir_ / "frames");
  cv::VideoWriter video((dir_ / "clip.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(320, 240));
  ASSERT_TRUE(video.isOpened());
  for (int i = 0; i < 4; ++i) {
    cv::Mat img(240, 320, CV_8UC3, kTable);
    for (int k = 0; k <= i % 3; ++k) ris::test::draw_disc(img, 60 + 90 * k, 120, 25, kBlue);
    image("frames/f" + std::to_string(i) + ".png", img);
    video.write(img);
  }
  video.release();
  const Result folder = ris("see " + (dir_ / "frames").string() + kSeg + " --json");
  ASSERT_EQ(folder.code, 0) << folder.out;
  auto lines = json_lines(folder.out);
  ASSERT_EQ(lines.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(lines[i]["objects"].size(), std::size_t(i % 3 + 1)) << i;
  EXPECT_THAT(lines[3]["source"].get<std::string>(), HasSubstr("f3.png"));

  const Result clip = ris("see " + (dir_ / "clip.avi").string() + kSeg + " --json --max-frames 3");
  ASSERT_EQ(clip.code, 0) << clip.out;
  lines = json_lines(clip.out);
  ASSERT_EQ(lines.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(lines[i]["objects"].size(), std::size_t(i + 1)) << i;

  // A corrupt file in the folder is said and passed; the others are still seen, and the run fails at the end.
  std::ofstream((dir_ / "frames" / "f1b.png").string()) << "not a PNG";
  const Result broken = ris("see " + (dir_ / "frames").string() + kSeg + " --json");
  EXPECT_EQ(broken.code, 1) << broken.out;
  EXPECT_THAT(broken.out, HasSubstr("f1b.png"));
  EXPECT_THAT(broken.out, HasSubstr("going on with the next frame"));
  EXPECT_THAT(broken.out, HasSubstr("1 of 5 frames could not be read"));
  lines = json_lines(broken.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_THAT(lines[2]["source"].get<std::string>(), HasSubstr("f2.png"));
}

TEST_F(VisionCli, DepthIntrinsicsAndTransformGiveRobotFramePositions) {
  cv::Mat img(240, 320, CV_8UC3, kTable);
  ris::test::draw_disc(img, 200, 100, 20, kBlue);
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(1000));
  const std::string color = image("c.png", img), d = image("d.png", depth);
  std::ofstream((dir_ / "T.json").string()) << "[[1,0,0,0.5],[0,1,0,0],[0,0,1,0.2],[0,0,0,1]]";
  const Result r = ris("see " + color + kSeg + " --json --depth " + d + " --intrinsics 300,300,159.5,119.5 --transform " +
                       (dir_ / "T.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 1u);
  const auto& o = lines[0]["objects"][0];
  EXPECT_NEAR(o["depth_m"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(o["camera"][0].get<double>(), (200 - 159.5) / 300.0, 1e-3);
  EXPECT_NEAR(o["robot"][0].get<double>(), 0.5 + (200 - 159.5) / 300.0, 1e-3);
  EXPECT_NEAR(o["robot"][2].get<double>(), 1.2, 1e-9);
}

TEST_F(VisionCli, TeachFromImagesThenRecognizeANovelCombinationInAScene) {
  const std::string names = " --feature-names area,h_mean,rectangularity";
  int i = 0;
  for (const auto& [red, large, round, words] :
       {std::tuple{true, false, true, "red small circle"}, std::tuple{true, true, false, "red large square"},
        std::tuple{false, false, false, "blue small square"}, std::tuple{true, true, true, "red large circle"},
        std::tuple{false, false, true, "blue small circle"}, std::tuple{false, true, false, "blue large square"}}) {
    const std::string img = teaching_image("t" + std::to_string(i++) + ".png", red, large, round);
    const Result t = ris(std::string("teach ") + words + " --image " + img + kSeg + names + db());
    ASSERT_EQ(t.code, 0) << t.out;
    EXPECT_THAT(t.out, HasSubstr("centre of the gaze"));
  }
  const Result schema = ris("schema" + db());
  EXPECT_THAT(schema.out, HasSubstr("rectangularity"));
  // A scene with the never-taught "blue large circle" among distractors.
  cv::Mat scene(240, 320, CV_8UC3, kTable);
  ris::test::draw_disc(scene, 60, 60, 15, kBlue);
  ris::test::draw_rect(scene, 240, 70, 80, 80, 0, kBlue);
  ris::test::draw_disc(scene, 230, 180, 40, kBlue);  // the answer
  ris::test::draw_disc(scene, 80, 180, 40, kRed);
  const std::string path = image("scene.png", scene);
  const std::string overlay = (dir_ / "winner.png").string();
  const Result r = ris("recognize blue large circle --json --image " + path + kSeg + " --overlay " + overlay + db());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["ranking"].size(), 4u);
  const int winner = j["ranking"][0]["index"];
  const Result seen = ris("see " + path + kSeg + " --json");
  const auto objects = json_lines(seen.out)[0]["objects"];
  EXPECT_NEAR(objects[winner]["features"]["centroid_x"].get<double>(), 230.0, 0.5) << r.out;
  EXPECT_FALSE(cv::imread(overlay).empty());
}

TEST_F(VisionCli, BadImagesAndEmptyFramesAreExplainedAndLoseNothing) {
  Result r = ris("see " + (dir_ / "missing.png").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("missing.png"));
  EXPECT_THAT(r.out, HasSubstr("does not exist"));
  std::ofstream((dir_ / "bad.jpg").string()) << "not a jpeg";
  EXPECT_TRUE(fails("see " + (dir_ / "bad.jpg").string(), 1, {"bad.jpg"}));
  r = ris("see " + (dir_ / "x.png").string() + " --method sobel");
  EXPECT_EQ(r.code, 2);
  const std::string blank_for_flags = image("flags.png", cv::Mat(60, 80, CV_8UC3, kTable));
  EXPECT_TRUE(fails("see --channels B+G " + blank_for_flags, 1, {"B+G"}));
  // A frame without objects is a normal result.
  const std::string blank = image("blank.png", cv::Mat(120, 160, CV_8UC3, kTable));
  r = ris("see " + blank + kSeg);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("0 object(s)"));
  // Teaching from it fails clearly and leaves the store as it was.
  ASSERT_EQ(ris("teach blue small circle --image " + teaching_image("t.png", false, false, true) + kSeg + db()).code, 0);
  EXPECT_TRUE(fails("teach red thing --image " + blank + kSeg + db(), 1, {"no object found"}));
  const Result words = ris("words" + db());
  EXPECT_THAT(words.out, HasSubstr("3 words, 1 pushes"));
  EXPECT_THAT(words.out, ::testing::Not(HasSubstr("thing")));
  EXPECT_TRUE(fails("teach red thing -f 1,2 --image " + blank + db(), 1, {"exactly one"}));
}

TEST_F(VisionCli, FlagsThatWouldBeIgnoredAreErrorsNamingThem) {
  const std::string img = image("one.png", cv::Mat(60, 80, CV_8UC3, kTable));
  const std::pair<std::string, std::string> cases[] = {
      {"see " + img + " --method canny --hue 10,20", "--hue applies to --method hsv"},
      {"see " + img + " --band 10,200 --method hsv", "--band applies to --method rgb"},
      {"see " + img + " --method canny --reject", "--reject"},
      {"see " + img + " --mesh m.ply", "--mesh applies to --cloud"},
      {"see --cloud synthetic --method canny", "--method applies to images"},
      {"see --cloud synthetic --max-frames 3", "--max-frames"},
      {"see " + img + " --transform T.json", "--transform needs --depth and --intrinsics"},
      {"teach red --features 1,2 --method hsv" + db(), "--method needs --image"},
      {"recognize red --scene s.json --hue 1,2" + db(), "--hue needs --image"}};
  for (const auto& [args, message] : cases) {
    const Result r = ris(args);
    EXPECT_EQ(r.code, 1) << args << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(message)) << args;
  }
  EXPECT_EQ(ris("see " + img + " --max-objects -1").code, 2);
  EXPECT_EQ(ris("see " + img + " --max-frames -1").code, 2);
  // Two images whose names say nothing about what they are: both are read.
  const std::string named_camera = image("camera.png", cv::Mat(60, 80, CV_8UC3, kTable));
  const Result both = ris("see " + named_camera + " " + img + " --json");
  ASSERT_EQ(both.code, 0) << both.out;
  EXPECT_EQ(json_lines(both.out).size(), 2u);
  // A failed teach leaves no store behind.
  const Result failed = ris("teach red thing --image " + img + kSeg + db());
  EXPECT_EQ(failed.code, 1);
  EXPECT_FALSE(std::filesystem::exists(db_));
}

TEST_F(VisionCli, SeeCloudSegmentsTheBuiltInTabletopAndExplainsBadClouds) {
  const std::string overlay = (dir_ / "cloud.png").string();
  Result r = ris("see --cloud synthetic:2 --json --overlay " + overlay + " --mesh " + (dir_ / "m.ply").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["objects"].size(), 3u);
  EXPECT_EQ(lines[0]["planes"].size(), 1u);
  EXPECT_FALSE(lines[0]["gaze_index"].is_null());
  EXPECT_EQ(cv::imread(overlay).size(), cv::Size(640, 480));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "m_0000.ply"));
  // A PCD of NaNs only is a cloud without objects, not an error.
  {
    std::ofstream pcd((dir_ / "nan.pcd").string());
    pcd << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
           "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\nnan nan nan\nnan nan nan\nnan nan nan\n";
  }
  r = ris("see --cloud " + (dir_ / "nan.pcd").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("0 finite"));
  EXPECT_THAT(r.out, HasSubstr("0 object(s)"));
  EXPECT_TRUE(fails("see --cloud " + (dir_ / "missing.pcd").string(), 1, {"missing.pcd"}));
  std::ofstream((dir_ / "junk.pcd").string()) << "garbage";
  EXPECT_TRUE(fails("see --cloud " + (dir_ / "junk.pcd").string(), 1, {"junk.pcd"}));
  EXPECT_TRUE(fails("see --cloud " + image("d.png", cv::Mat(10, 10, CV_16UC1, cv::Scalar(900))), 1, {"--intrinsics"}));
  EXPECT_TRUE(fails("see --cloud synthetic:x", 1, {"seed"}));
}

}  // namespace

namespace {

TEST_F(VisionCli, ImagineDrawsAQueryFromTheDrawingExperimentsStore) {
  const std::string out = (dir_ / "drawing").string();
  Result r = ris("experiment drawing --no-grid --comparison-seeds 0 --predictors contextual --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("top blue"));
  const std::string png = (dir_ / "blue.png").string();
  r = ris("imagine top blue --json --db " + out + "/drawing.db -o " + png);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["mean_normalized_error"].get<double>(), 0.05);
  EXPECT_TRUE(j["in_region"].get<bool>());
  EXPECT_EQ(cv::imread(png).size(), cv::Size(100, 100));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "blue.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "blue_stroke.json"));
  // CMA-ES on the same query; unknown words and stores not taught from images are explained.
  r = ris("imagine top blue --optimizer cmaes --db " + out + "/drawing.db -o " + png);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("mean normalized error"));
  EXPECT_TRUE(fails("imagine top purple --db " + out + "/drawing.db -o " + png, 1, {"purple"}));
  r = ris("imagine top blue --surface 0.3,0.3,-0.1 --db " + out + "/drawing.db -o " + png);
  EXPECT_EQ(r.code, 0) << r.out;  // a surface below the robot's origin is fine
  EXPECT_TRUE(fails("imagine top blue --surface 0,0.3,0 --db " + out + "/drawing.db -o " + png, 1, {"--surface"}));
  EXPECT_TRUE(fails("imagine top blue --db " + out + "/drawing.db -o " + (dir_ / "noext").string(), 1, {".png"}));
  ASSERT_EQ(ris("teach top left -f 20,80" + db()).code, 0);
  EXPECT_TRUE(fails("imagine top" + db() + " -o " + png, 1, {"not an image feature"}));
  // Same names, other conventions (the spatial experiment's y points up): refused, not drawn upside down.
  const std::string spatial = " --db " + (dir_ / "spatial.db").string();
  ASSERT_EQ(ris("schema " + std::string(RIS_SOURCE_DIR) + "/examples/spatial_schema.json" + spatial).code, 0);
  ASSERT_EQ(ris("teach top right -f 80,80" + spatial).code, 0);
  EXPECT_TRUE(fails("imagine top right" + spatial + " -o " + png, 1, {"not the image feature"}));
}

}  // namespace
