// Pinhole intrinsics from and to JSON.
#include "ris/vision/camera.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::vision {
namespace {

TEST(PinholeIntrinsics, JsonRoundTripsAndNeedsEveryField) {
  const PinholeIntrinsics k{600.5, 610.25, 330.0, 245.5};
  const PinholeIntrinsics r = PinholeIntrinsics::from_json(k.to_json());
  EXPECT_EQ(r.to_json(), k.to_json());
  EXPECT_EQ(r.fx, 600.5);
  EXPECT_EQ(r.cy, 245.5);
  EXPECT_EQ(r.project(r.deproject(100, 50, 0.7)), k.project(k.deproject(100, 50, 0.7)));
  // fx, fy, cx and cy are required; a wrong type and an unknown key name their path; validate() runs.
  RIS_EXPECT_THROW_MSG(PinholeIntrinsics::from_json({{"fx", 500}, {"fy", 500}, {"cx", 320}}), InputError,
                       "intrinsics.cy", "required", "missing");
  RIS_EXPECT_THROW_MSG(PinholeIntrinsics::from_json({{"fx", "500"}, {"fy", 500}, {"cx", 320}, {"cy", 240}}), InputError,
                       "intrinsics.fx", "a number", "'500'");
  RIS_EXPECT_THROW_MSG(
      PinholeIntrinsics::from_json({{"fx", 500}, {"fy", 500}, {"cx", 320}, {"cy", 240}, {"k1", 0.1}}, "camera.intrinsics"),
      InputError, "camera.intrinsics.k1", "unknown field 'k1'");
  RIS_EXPECT_THROW_MSG(PinholeIntrinsics::from_json({{"fx", -5}, {"fy", 500}, {"cx", 320}, {"cy", 240}}), InputError,
                       "fx = -5");
}

}  // namespace
}  // namespace ris::vision
