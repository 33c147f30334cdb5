// MuJoCo essentials: models compiled from MJCF text or files with MuJoCo's own message on errors, named
// elements, serial numbers, the simulation data, and MuJoCo's warnings and errors collected instead of printed.
#include "ris/sim/mujoco.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ris/core/error.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class MujocoModel : public test::MujocoTest {};

// A free ball 1 m above the origin, nothing under it.
const char* const kBall = R"(<mujoco model="ball">
  <compiler autolimits="true"/>
  <worldbody>
    <body name="ball" pos="0 0 1">
      <joint name="ball_free" type="free"/>
      <geom name="ball_geom" type="sphere" size="0.05" mass="0.1"/>
    </body>
  </worldbody>
</mujoco>
)";

bool any_contains(const std::vector<std::string>& messages, const std::string& part) {
  for (const std::string& m : messages)
    if (m.find(part) != std::string::npos) return true;
  return false;
}

TEST_F(MujocoModel, CompilesMjcfTextAndFindsItsNamedElements) {
  const Model model = Model::from_xml(kBall);
  ASSERT_NE(model.get(), nullptr);
  EXPECT_EQ(model.get()->nbody, 2);  // the world and the ball
  EXPECT_EQ(model.get()->nq, 7);     // a free joint: position and quaternion
  EXPECT_EQ(model.get()->ngeom, 1);
  EXPECT_EQ(model.id(mjOBJ_BODY, "ball"), 1);
  EXPECT_EQ(model.id(mjOBJ_JOINT, "ball_free"), 0);
  EXPECT_EQ(model.id(mjOBJ_GEOM, "ball_geom"), 0);
  RIS_EXPECT_THROW_MSG(model.id(mjOBJ_BODY, "cube"), InputError, "the model has no body named 'cube'");
  // A name of another type of element is not found either.
  RIS_EXPECT_THROW_MSG(model.id(mjOBJ_GEOM, "ball"), InputError, "no geom named 'ball'");
}

TEST_F(MujocoModel, BadMjcfTextGetsMujocosMessageNamingTheProblem) {
  RIS_EXPECT_THROW_MSG(Model::from_xml("<mujoco><worldbody><bogus/></worldbody></mujoco>"), InputError, "MJCF",
                       "unrecognized element", "'bogus'");
  RIS_EXPECT_THROW_MSG(
      Model::from_xml(R"(<mujoco><worldbody><geom type="sphere" size="0.1" colour="red"/></worldbody></mujoco>)"),
      InputError, "MJCF", "unrecognized attribute: 'colour'");
  RIS_EXPECT_THROW_MSG(
      Model::from_xml(R"(<mujoco><worldbody><geom name="bad" type="sphere" size="-1"/></worldbody></mujoco>)"),
      InputError, "MJCF", "must be positive", "'bad'");
  RIS_EXPECT_THROW_MSG(Model::from_xml("<mujoco><worldbody>"), InputError, "MJCF", "XML parse error");
  RIS_EXPECT_THROW_MSG(Model::from_xml("  \n"), InputError, "MJCF");
}

// No text at all is bad input too (MuJoCo's VFS refuses an empty file with mju_error, which must not escape as a
// SimulationError).
TEST_F(MujocoModel, EmptyMjcfTextIsAnInputError) {
  RIS_EXPECT_THROW_MSG(Model::from_xml(""), InputError, "MJCF");
}

TEST_F(MujocoModel, FilesLoadOrNameThePath) {
  test::TempDir dir;
  const std::filesystem::path good = dir / "ball.xml";
  test::write_bytes(good, kBall);
  const Model model = Model::from_file(good.string());
  EXPECT_EQ(model.get()->nbody, 2);
  EXPECT_EQ(model.id(mjOBJ_BODY, "ball"), 1);

  const std::filesystem::path bad = dir / "bad.xml";
  test::write_bytes(bad, "<mujoco><worldbody><bogus/></worldbody></mujoco>");
  RIS_EXPECT_THROW_MSG(Model::from_file(bad.string()), InputError, "MJCF file '" + bad.string() + "'",
                       "unrecognized element");
  const std::string missing = (dir / "missing.xml").string();
  RIS_EXPECT_THROW_MSG(Model::from_file(missing), InputError, "MJCF file '" + missing + "' does not exist");
  RIS_EXPECT_THROW_MSG(Model::from_file(dir.path().string()), InputError, "MJCF file '" + dir.path().string() + "'");
}

TEST_F(MujocoModel, EveryCompiledModelHasItsOwnSerialWhichAMoveKeeps) {
  Model a = Model::from_xml(kBall);
  const Model b = Model::from_xml(kBall);
  EXPECT_NE(a.serial(), b.serial()) << "the same text compiled twice is two models";
  EXPECT_NE(a.get(), b.get());
  const std::uint64_t serial = a.serial();
  const mjModel* raw = a.get();
  const Model moved = std::move(a);
  EXPECT_EQ(moved.serial(), serial);
  EXPECT_EQ(moved.get(), raw);
}

TEST_F(MujocoModel, DataStartsAtTheModelsInitialStateAndEachRunsOnItsOwn) {
  const Model model = Model::from_xml(kBall);
  Data falling(model), resting(model);
  ASSERT_NE(falling.get(), nullptr);
  EXPECT_NE(falling.get(), resting.get());
  EXPECT_EQ(falling.get()->time, 0.0);
  for (int i = 0; i < model.get()->nq; ++i) EXPECT_EQ(falling.get()->qpos[i], model.get()->qpos0[i]) << i;
  EXPECT_EQ(falling.get()->qpos[2], 1.0);  // the ball's height
  EXPECT_EQ(falling.get()->qpos[3], 1.0);  // an identity quaternion
  // 0.2 s of free fall: 1/2 g t² = 0.196 m.
  const int steps = static_cast<int>(std::lround(0.2 / model.get()->opt.timestep));
  for (int k = 0; k < steps; ++k) mj_step(model.get(), falling.get());
  EXPECT_NEAR(falling.get()->time, 0.2, 1e-9);
  EXPECT_NEAR(falling.get()->qpos[2], 1.0 - 0.5 * 9.81 * 0.2 * 0.2, 0.01);
  EXPECT_NEAR(falling.get()->qpos[0], 0.0, 1e-12) << "it falls straight";
  // The other data did not move.
  EXPECT_EQ(resting.get()->time, 0.0);
  EXPECT_EQ(resting.get()->qpos[2], 1.0);
}

TEST_F(MujocoModel, WarningsAreCollectedUntilCleared) {
  EXPECT_TRUE(MujocoMessages::warnings().empty()) << "the fixture starts with none";
  mju_warning("ris test: the first warning");
  mju_warning_i("ris test: warning number %d", 2);
  const std::vector<std::string> w = MujocoMessages::warnings();
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("ris test: the first warning"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("ris test: warning number 2"), std::string::npos) << w[1];
  MujocoMessages::clear();
  EXPECT_TRUE(MujocoMessages::warnings().empty());
}

TEST_F(MujocoModel, AnUnstableSimulationIsResetWithAWarning) {
  const Model model = Model::from_xml(kBall);
  Data data(model);
  data.get()->qpos[2] = std::numeric_limits<double>::quiet_NaN();
  mj_step(model.get(), data.get());
  const std::vector<std::string> w = MujocoMessages::warnings();
  EXPECT_TRUE(any_contains(w, "QPOS")) << testing::PrintToString(w);
  EXPECT_TRUE(any_contains(w, "unstable")) << testing::PrintToString(w);
  EXPECT_GT(data.get()->warning[mjWARN_BADQPOS].number, 0);
  // MuJoCo reset the state: the ball is back near its start.
  for (int i = 0; i < model.get()->nq; ++i) EXPECT_TRUE(std::isfinite(data.get()->qpos[i])) << i;
  EXPECT_NEAR(data.get()->qpos[2], 1.0, 1e-3);
  MujocoMessages::clear();  // expected here
}

TEST_F(MujocoModel, MujocosErrorsThrowInsteadOfEndingTheProcess) {
  RIS_EXPECT_THROW_MSG(mju_error("ris test: an error"), SimulationError, "MuJoCo error: ris test: an error");
  RIS_EXPECT_THROW_MSG(mju_error_i("ris test: error %d", 3), SimulationError, "ris test: error 3");
  // Still usable afterwards.
  const Model model = Model::from_xml(kBall);
  Data data(model);
  mj_step(model.get(), data.get());
  EXPECT_GT(data.get()->time, 0.0);
}

}  // namespace
}  // namespace ris::sim
