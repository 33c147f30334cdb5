// Watching the world: a recording of the camera (and a window) while the world runs.
#include "ris/sim/watching.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ris/core/error.h"
#include "ris/sim/viewer.h"
#include "ris/sim/world.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

class SimWatching : public test::MujocoTest {};

TEST_F(SimWatching, RecordsTheCameraWhileItLivesAndStopsOnFinish) {
  const test::TempDir dir;
  SimWorld world(TabletopScene{});
  {
    sim::Watching watching(world, {dir / "frames", 10.0, false});
    world.wait(1.0);
    EXPECT_NEAR(double(watching.frames()), 10.0, 1.0);
    EXPECT_EQ(watching.summary(), "; " + std::to_string(watching.frames()) + " frames recorded to " + (dir / "frames").string());
    const std::size_t at_finish = watching.frames();
    watching.finish();
    world.wait(0.5);
    EXPECT_EQ(watching.frames(), at_finish);
    watching.hold();  // no window: returns at once
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "frame_00000.png"));
  {
    sim::Watching nothing(world, {});
    world.wait(0.2);
    EXPECT_EQ(nothing.frames(), 0u);
    EXPECT_EQ(nothing.summary(), "");
  }
  RIS_EXPECT_THROW_MSG(sim::Watching(world, {dir / "frames", 10.0, false}), InputError, "already holds recorded frames");
  RIS_EXPECT_THROW_MSG(sim::Watching(world, {dir / "other", 0.0, false}), InputError, "fps = 0");
  if (!Viewer::display_available())
    RIS_EXPECT_THROW_MSG(sim::Watching(world, {"", 25.0, true}), EnvironmentError, "no display");
}

}  // namespace
}  // namespace ris::sim
