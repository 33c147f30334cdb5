// The model of where the camera measures a box of known size, and its inverse.
#include "ris/vision/box_sight.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::vision {
namespace {

// A 640 × 480 camera `height` m above the robot's origin looking straight down (optical z = −world z), or with
// its optical axis turned `tilt_deg` from there toward +y, like the person's-side camera of the actions.
CameraModel camera_above(double height, double tilt_deg = 0.0) {
  CameraModel c;
  c.intrinsics = PinholeIntrinsics::from_fovy(640, 480, 45.0);
  Eigen::Matrix3d down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // optical x = world x, optical y = −world y, optical z = −world z
  c.robot_from_camera.linear() = Eigen::AngleAxisd(tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()) * down;
  c.robot_from_camera.translation() = c.robot_from_camera.linear() * Eigen::Vector3d(0, 0, -height);
  return c;
}

BoxShape cube_at(const Eigen::Vector3d& centre, double half = 0.03) {
  BoxShape b;
  b.robot_from_box.translation() = centre;
  b.half_extents.setConstant(half);
  return b;
}

TEST(BoxSight, SeenFromStraightAboveABoxIsMeasuredAtItsTopFace) {
  const CameraModel camera = camera_above(0.8);
  const auto p = seen_point(cube_at({0, 0, 0.03}), camera);
  ASSERT_TRUE(p);
  // Only the top face shows: the mean pixel is its centre, every depth is the top's.
  EXPECT_NEAR(p->x(), 0.0, 5e-4);
  EXPECT_NEAR(p->y(), 0.0, 5e-4);
  EXPECT_NEAR(p->z(), 0.06, 1e-6);
}

TEST(BoxSight, SeenObliquelyTheMeasuredPointLiesTowardTheCameraAndBelowTheTop) {
  // Tilted 30°, the camera sees the box's top and its face toward the camera.
  const CameraModel camera = camera_above(0.8, 30.0);
  const Eigen::Vector3d eye = camera.robot_from_camera.translation();
  const Eigen::Vector3d centre = eye + 0.85 * camera.robot_from_camera.linear().col(2);
  const auto p = seen_point(cube_at(centre), camera);
  ASSERT_TRUE(p);
  const Eigen::Vector2d toward = (eye - centre).head<2>().normalized();
  const Eigen::Vector2d shift = (*p - centre).head<2>();
  EXPECT_NEAR(shift.x(), 0.0, 1e-3) << "the view is symmetric in x";
  EXPECT_GT(shift.dot(toward), 0.005) << "toward the camera";
  EXPECT_LT(shift.dot(toward), 0.03) << "within the box";
  EXPECT_LT(p->z() - centre.z(), 0.03 - 0.005) << "below the top face";
  EXPECT_GT(p->z() - centre.z(), 0.0) << "above the centre: the top face shows too";
}

TEST(BoxSight, TheCentreSeenAtAPointGivesThatPoint) {
  const CameraModel camera = camera_above(0.8, 30.0);
  const Eigen::Vector3d centre = camera.robot_from_camera.translation() + 0.8 * camera.robot_from_camera.linear().col(2) +
                                 Eigen::Vector3d(0.05, 0.02, 0.0);
  BoxShape box = cube_at(centre);
  box.robot_from_box.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d seen = *seen_point(box, camera);
  // From a guess 2 cm off, free in 3-D and resting at the centre's height.
  BoxShape guess = box;
  guess.robot_from_box.translation() += Eigen::Vector3d(0.02, -0.02, 0.02);
  const auto free = centre_seen_at(seen, guess, camera);
  ASSERT_TRUE(free);
  EXPECT_LT((*free - centre).norm(), 5e-4) << free->transpose();
  const auto resting = centre_seen_at(seen, guess, camera, centre.z());
  ASSERT_TRUE(resting);
  EXPECT_LT((*resting - centre).norm(), 5e-4) << resting->transpose();
  EXPECT_EQ(resting->z(), centre.z());
}

TEST(BoxSight, ABoxOutOfViewOrBehindTheCameraIsNotSeenAndBadSizesAreNamed) {
  const CameraModel camera = camera_above(0.8);
  EXPECT_FALSE(seen_point(cube_at({3.0, 0.0, 0.03}), camera)) << "outside the image";
  EXPECT_FALSE(seen_point(cube_at({0.0, 0.0, 1.0}), camera)) << "behind the camera";
  BoxShape flat = cube_at({0, 0, 0.03});
  flat.half_extents.z() = 0.0;
  RIS_EXPECT_THROW_MSG(seen_point(flat, camera), InputError, "half extents", "(0.03, 0.03, 0)");
  flat.half_extents.z() = std::nan("");
  RIS_EXPECT_THROW_MSG(seen_point(flat, camera), InputError, "half extents");
  RIS_EXPECT_THROW_MSG(centre_seen_at(Eigen::Vector3d(0, std::nan(""), 0), cube_at({0, 0, 0.03}), camera), InputError,
                       "not finite");
  EXPECT_FALSE(centre_seen_at(Eigen::Vector3d(3.0, 0.0, 0.06), cube_at({0, 0, 0.03}), camera))
      << "a point no view of the box gives";
}

}  // namespace
}  // namespace ris::vision
