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
  p.path_evaluations = 41;
  const ActionsResult r = run_actions(p);
  ASSERT_EQ(r.executions.size(), 3u) << "push and place from ris' start, push again from the path";
  EXPECT_EQ(r.executions[0].handling, execution::Handling::pushed);
  EXPECT_EQ(r.executions[1].handling, execution::Handling::suction);
  for (int k = 0; k < 2; ++k) {
    const auto& e = r.executions[std::size_t(k)];
    EXPECT_EQ(e.ik_start, execution::IkStart::contact);
    EXPECT_LT(e.result.rms_m.maxCoeff(), 0.02) << e.action;
    EXPECT_GT(e.result.evaluations, 40u);
  }
  // From the IK of the effect alone the finger slides over the box's top: the box stays behind (the push is 12 cm).
  const auto& path = r.executions[2];
  EXPECT_EQ(path.label(), "push from the path");
  EXPECT_EQ(path.ik_start, execution::IkStart::path);
  EXPECT_GT(path.result.ik_seed_rms_m.x(), 0.03);
  EXPECT_LE(path.result.discrepancy, path.result.ik_seed_discrepancy) << "the search keeps the best it found";
  // Place lifts the box 12 cm and puts it down 12 cm further along x: z is tested.
  const auto& place = r.executions[1].generalized;
  EXPECT_GT(place(0.5).z() - place(0.0).z(), 0.1);
  EXPECT_GT(place(1.0).x() - place(0.0).x(), 0.1);
  const test::TempDir dir;
  const auto files = write_actions_report(r, dir.path());
  EXPECT_EQ(files.size(), 5u);  // three figures, the report, the JSON
  for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  EXPECT_EQ(r.to_json()["executions"][0]["handling"], "pushed");
  EXPECT_EQ(r.to_json()["executions"][2]["ik_start"], "path");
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
