#include "ris/features/relation_features.h"

#include <gtest/gtest.h>

#include <limits>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::features {
namespace {

Placement at(double x, double y, double z = 0.004, double width = 0.05) { return {Eigen::Vector3d(x, y, z), width}; }

double feature(const Eigen::VectorXd& f, const char* name) { return f[Eigen::Index(*relation_schema().index_of(name))]; }

TEST(RelationFeatures, OnNextToAwayFromAndBetweenAreWhereTheyShouldBe) {
  const Placement red = at(0.30, 0.10), green = at(0.40, 0.10);
  // On: over the centre, one thickness higher.
  Eigen::VectorXd f = relation_features(at(0.2, 0.0), at(0.401, 0.10, 0.008), {green});
  EXPECT_NEAR(feature(f, "distance"), 0.02, 1e-9);
  EXPECT_NEAR(feature(f, "rise"), 0.004, 1e-12);
  EXPECT_LT(feature(f, "approach"), -2.0);
  // Next to: beside it, 1.2 widths from its centre, at table height.
  f = relation_features(at(0.2, 0.0), at(0.40, 0.16), {green});
  EXPECT_NEAR(feature(f, "distance"), 1.2, 1e-9);
  EXPECT_NEAR(feature(f, "offset_y"), 1.2, 1e-9);
  EXPECT_NEAR(feature(f, "offset_x"), 0.0, 1e-9);
  EXPECT_NEAR(feature(f, "rise"), 0.0, 1e-12);
  // Away from: 0.1 m farther than it was, in widths.
  f = relation_features(at(0.45, 0.10), at(0.55, 0.10), {green});
  EXPECT_NEAR(feature(f, "approach"), 2.0, 1e-9);
  // Between: a quarter of the way from red to green, 0.01 m off the line.
  f = relation_features(at(0.2, 0.0), at(0.325, 0.11), {red, green});
  EXPECT_NEAR(feature(f, "along"), 0.25, 1e-9);
  EXPECT_NEAR(feature(f, "across"), 0.2, 1e-9);
  EXPECT_NEAR(feature(f, "distance"), std::hypot(0.025, 0.01) / 0.05, 1e-9);
  // One reference: no along or across.
  f = relation_features(at(0.2, 0.0), at(0.325, 0.11), {red});
  EXPECT_EQ(feature(f, "along"), 0.0);
  EXPECT_EQ(feature(f, "across"), 0.0);
  EXPECT_EQ(f.size(), Eigen::Index(relation_schema().size()));
}

TEST(RelationFeatures, StayWithinTheSchemasRanges) {
  const Eigen::VectorXd f = relation_features(at(0, 0), at(5.0, -5.0), {at(0, 0, 0.004, 0.01)});
  EXPECT_EQ(feature(f, "offset_x"), 10.0);
  EXPECT_EQ(feature(f, "offset_y"), -10.0);
  EXPECT_EQ(feature(f, "distance"), 15.0);
}

TEST(RelationFeatures, BadPlacementsAreRefusedNamingWhy) {
  const Placement ok = at(0.3, 0.1);
  RIS_EXPECT_THROW_MSG(relation_features(ok, ok, {}), InputError, "0 reference");
  RIS_EXPECT_THROW_MSG(relation_features(ok, ok, {ok, ok, ok}), InputError, "3 reference");
  RIS_EXPECT_THROW_MSG(relation_features(ok, ok, {at(0.3, 0.1, 0.0, 0.0)}), InputError, "width 0");
  Placement nan = ok;
  nan.centre.x() = std::numeric_limits<double>::quiet_NaN();
  RIS_EXPECT_THROW_MSG(relation_features(ok, nan, {ok}), InputError, "object after", "non-finite");
  RIS_EXPECT_THROW_MSG(relation_features(ok, ok, {nan}), InputError, "reference", "non-finite");
}

}  // namespace
}  // namespace ris::features
