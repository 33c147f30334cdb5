// Example 1: teach words on features, then ask for a combination never taught together.
//
// Build against an installed ris (see examples/downstream/CMakeLists.txt) and run: ./01_imagine
#include <iostream>

#include "ris/inference/predictor_factory.h"
#include "ris/inference/recognition.h"

int main() {
  using namespace ris;
  // The Feature Space: a marker's position in an image, in pixels.
  grounding::SemanticPointCloud cloud(features::FeatureSchema({{"x", "px", 0, 100, false}, {"y", "px", 0, 100, false}}));
  // Teaching: each push adds one point per word, all at the measured features.
  cloud.push({"top", "left"}, Eigen::Vector2d(15, 85));
  cloud.push({"top", "middle"}, Eigen::Vector2d(50, 82));
  cloud.push({"top", "right"}, Eigen::Vector2d(85, 86));
  cloud.push({"middle", "right"}, Eigen::Vector2d(82, 50));
  cloud.push({"bottom", "left"}, Eigen::Vector2d(18, 15));
  cloud.push({"bottom", "middle"}, Eigen::Vector2d(52, 18));
  cloud.push({"middle", "left"}, Eigen::Vector2d(16, 48));
  // "bottom right" was never taught together: each predictor imagines it.
  for (const std::string& name : inference::predictor_names()) {
    auto predictor = inference::make_predictor(name);
    const inference::Prediction p = predictor->predict(cloud, {"bottom", "right"});
    std::cout << name << ": bottom right is at (" << p.point[0] << ", " << p.point[1] << ") px"
              << (p.low_confidence ? " [low confidence]" : "") << "\n";
  }
  // Recognition: which object of a scene is the bottom right one?
  auto predictor = inference::make_predictor("contextual");
  const inference::Prediction p = predictor->predict(cloud, {"bottom", "right"});
  const std::vector<features::SceneObject> scene{{"cup", Eigen::Vector2d(20, 80), std::nullopt},
                                                  {"pen", Eigen::Vector2d(82, 18), Eigen::Vector3d(0.4, -0.2, 0.0)}};
  const inference::Ranking r = inference::recognize(p, cloud.schema(), scene);
  std::cout << "the bottom right object is the " << scene[r.matches.front().index].label << "\n";
  return scene[r.matches.front().index].label == "pen" ? 0 : 1;
}
