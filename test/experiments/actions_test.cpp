#include "ris/experiments/actions.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "ris/core/error.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

class Actions : public test::MujocoTest {};

TEST_F(Actions, EachActionIsExecutedWithItsHandlingFromTheIkStartAndReported) {
  ActionsParams p;
  p.world = "ideal";
  p.sensor = execution::Sensor::ground_truth;
  p.demonstrations = 3;
  p.executed = {"push", "place"};
  p.evaluations = 41;
  p.recognition = false;
  const ActionsResult r = run_actions(p);
  ASSERT_EQ(r.executions.size(), 2u);
  EXPECT_EQ(r.executions[0].handling, execution::Handling::pushed);
  EXPECT_EQ(r.executions[1].handling, execution::Handling::suction);
  for (const auto& e : r.executions) {
    EXPECT_LT(e.result.rms_m.maxCoeff(), 0.02) << e.action;
    EXPECT_GT(e.result.evaluations, 40u);
  }
  // Place lifts the box 12 cm and puts it down 12 cm further along x: z is tested.
  const auto& place = r.executions[1].generalized;
  EXPECT_GT(place(0.5).z() - place(0.0).z(), 0.1);
  EXPECT_GT(place(1.0).x() - place(0.0).x(), 0.1);
  const test::TempDir dir;
  const auto files = write_actions_report(r, dir.path());
  EXPECT_EQ(files.size(), 4u);  // two figures, the report, the JSON
  for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  EXPECT_EQ(r.to_json()["executions"][0]["handling"], "pushed");
  p.executed = {"paint"};
  RIS_EXPECT_THROW_MSG(run_actions(p), InputError, "'paint' cannot be executed");
  // The parameters round-trip through JSON, the DTW's mode by its name.
  p.executed = {"push"};
  p.dtw_mode = execution::DtwMode::joint;
  const ActionsParams q = ActionsParams::from_json(p.to_json());
  EXPECT_EQ(q.dtw_mode, execution::DtwMode::joint);
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(ActionsParams{}.dtw_mode, execution::DtwMode::rms);
  RIS_EXPECT_THROW_MSG(ActionsParams::from_json({{"dtw_mode", "diagonal"}}), InputError, "dtw_mode", "'diagonal'");
}

}  // namespace
}  // namespace ris::experiments
