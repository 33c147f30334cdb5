#include "ris/robot/arm_drawing.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::robot {
namespace {

TEST(ArmDrawingParams, JsonRoundTripsAndNamesBadFields) {
  ArmDrawingParams p;
  p.sheet = {0.05, 0.1, 0.15, 0.12};
  p.draw.speed_m_s = 0.05;
  p.pen_width_m = 0.003;
  p.capture_scale = 2;
  const ArmDrawingParams q = ArmDrawingParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.sheet.centre_x, 0.05);
  EXPECT_EQ(q.sheet.height_m, 0.12);
  EXPECT_EQ(q.draw.speed_m_s, 0.05);
  EXPECT_EQ(q.pen_width_m, 0.003);
  EXPECT_EQ(q.capture_scale, 2);
  RIS_EXPECT_THROW_MSG(ArmDrawingParams::from_json({{"capture_scale", "big"}}), InputError,
                       "drawing.capture_scale: expected an integer in [", "got 'big'");
  RIS_EXPECT_THROW_MSG(ArmDrawingParams::from_json({{"pen", 0.002}}), InputError, "drawing.pen", "unknown field 'pen'");
  RIS_EXPECT_THROW_MSG(ArmDrawingParams::from_json({{"capture_scale", 40}}), InputError, "capture_scale = 40");
}

}  // namespace
}  // namespace ris::robot
