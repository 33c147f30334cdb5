// Example 2: the robot's eyes. Segment camera frames handed over in memory (as a simulated camera would), ground
// words on the object at the centre of the gaze, find a described object in a new frame, and segment a depth
// cloud of a tabletop.
//
// Build against an installed ris (see examples/downstream/CMakeLists.txt) and run: ./02_see
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "ris/inference/predictor_factory.h"
#include "ris/inference/recognition.h"
#include "ris/cloud/segmentation.h"
#include "ris/vision/frame_source.h"
#include "ris/vision/image_features.h"
#include "ris/vision/image_segmentation.h"
#include "ris/cloud/synthetic_tabletop.h"

namespace {
// A 320×240 frame: a filled circle or square of `size` px at the centre, in BGR `colour`, on a white table.
cv::Mat frame_with(bool round, int size, const cv::Scalar& color) {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(235, 235, 235));
  if (round) cv::circle(img, {160, 120}, size / 2, color, cv::FILLED);
  else cv::rectangle(img, cv::Rect(160 - size / 2, 120 - size / 2, size, size), color, cv::FILLED);
  return img;
}
}  // namespace

int main() {
  using namespace ris;
  const cv::Scalar red(40, 40, 210), blue(210, 90, 40);
  // Segment every saturated object, whatever its hue (thesis method 2 with a saturation guard).
  vision::SegmentationParams params;
  params.method = vision::SegmentationMethod::hsv_hue;
  params.hsv = {0, 360, vision::Band::pass, 80, 0};
  vision::ImageSegmenter segmenter(params);

  // The Grounding Core keeps three of the 23 image features.
  const std::vector<std::string> names = {"area", "h_mean", "rectangularity"};
  const features::FeatureSchema full = vision::image_feature_schema(320, 240);
  grounding::SemanticPointCloud cloud(full.select(names));

  // Teaching: frames arrive in memory with the words a person said.
  vision::MemoryFrameSource camera("demo camera");
  const std::vector<std::pair<std::vector<std::string>, cv::Mat>> lessons = {
      {{"red", "small", "circle"}, frame_with(true, 30, red)},   {{"red", "large", "square"}, frame_with(false, 90, red)},
      {{"blue", "small", "square"}, frame_with(false, 30, blue)}, {{"red", "large", "circle"}, frame_with(true, 90, red)},
      {{"blue", "small", "circle"}, frame_with(true, 30, blue)},  {{"blue", "large", "square"}, frame_with(false, 90, blue)}};
  for (const auto& [words, img] : lessons) {
    vision::Frame f;
    f.bgr = img;
    camera.push(std::move(f));
  }
  camera.close();  // the end of the lesson: next() returns false once the frames are taken
  vision::Frame frame;
  for (std::size_t k = 0; camera.next(frame); ++k) {
    const vision::ImageSegmentation seg = segmenter.segment(frame);
    if (!seg.gaze) continue;  // nothing in view: a normal outcome
    cloud.push(lessons[k].first, full.select(seg.objects[*seg.gaze].features, names));
  }

  // A scene with a blue large circle, a combination never taught together.
  cv::Mat scene(240, 320, CV_8UC3, cv::Scalar(235, 235, 235));
  cv::circle(scene, {70, 70}, 15, blue, cv::FILLED);
  cv::rectangle(scene, cv::Rect(200, 30, 80, 80), blue, cv::FILLED);
  cv::circle(scene, {230, 180}, 40, blue, cv::FILLED);
  cv::circle(scene, {80, 180}, 40, red, cv::FILLED);
  const vision::ImageSegmentation seen = segmenter.segment(scene);
  std::vector<features::SceneObject> objects;
  for (const auto& o : seen.objects)
    objects.push_back({"object", full.select(o.features, names), std::nullopt});
  auto predictor = inference::make_predictor("contextual");
  const auto ranking = inference::recognize(predictor->predict(cloud, {"blue", "large", "circle"}), cloud.schema(), objects);
  const auto& best = seen.objects[ranking.matches.at(0).index];
  std::cout << "blue large circle: the object at pixel (" << best.pixel.x() << ", " << best.pixel.y() << ")\n";

  // 3D: a Kinect-like depth cloud of a table with three objects.
  const cloud::SyntheticTabletop tabletop = cloud::make_synthetic_tabletop();
  const cloud::CloudSegmentation seg3d = cloud::CloudSegmenter().segment(tabletop.cloud, tabletop.intrinsics);
  std::cout << seg3d.objects.size() << " objects on the table; the one at the gaze is at "
            << seg3d.objects.at(*seg3d.gaze_index).centroid.transpose() << " m\n";
  const bool ok = std::abs(best.pixel.x() - 230) < 1 && seg3d.objects.size() == 3;
  return ok ? 0 : 1;
}
