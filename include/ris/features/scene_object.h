// An object as perception hands it to recognition: what it is called, its measured features and where it is.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace ris::features {

/// An object perceived in the current scene.
struct SceneObject {
  std::string label;                       ///< Any identifier, e.g. "#3" (the third object seen) or a token name.
  Eigen::VectorXd features;                ///< Raw features, in the schema's order and units.
  std::optional<Eigen::Vector3d> position; ///< Robot-frame position [m], when known.
};

}  // namespace ris::features
