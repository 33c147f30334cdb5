// The viewer: a window on the world, or a clear word on what is missing.
#include "ris/sim/viewer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "ris/core/error.h"
#include "ris/sim/world.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

// Headless here: the viewer says what is missing instead of crashing (a display is tested by hand).
TEST(Viewer, WithoutADisplayItExplainsWhatIsMissing) {
  if (Viewer::display_available()) GTEST_SKIP() << "a display exists";
  const Model model = Model::from_xml(TabletopScene{}.mjcf());
  RIS_EXPECT_THROW_MSG(Viewer(model, "test"), EnvironmentError, "no display", "--record");
}

}  // namespace
}  // namespace ris::sim
