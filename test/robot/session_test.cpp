// A session with the robot: the store, the world of a scene, the State Machine and the replies' voice.
#include "ris/robot/session.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "ris/core/error.h"
#include "ris/speech/audio.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::robot {
namespace {

using test::TempDir;

class RobotSession : public test::MujocoTest {};

// Two tokens, the green square under the camera's gaze.
std::string two_tokens(const TempDir& dir) {
  sim::TabletopScene scene;
  sim::Token square, disc;
  square.name = "green_large_square", square.shape = sim::TokenShape::square, square.color = "green";
  square.x = 0.01, square.y = -0.02;
  disc.name = "red_large_disc", disc.shape = sim::TokenShape::disc, disc.color = "red";
  disc.x = 0.15, disc.y = 0.1;
  scene.tokens = {square, disc};
  const std::string file = (dir / "scene.json").string();
  test::write_bytes(file, scene.to_json().dump());
  return file;
}

TEST_F(RobotSession, TeachesTouchesAndSpeaksEachReplyToItsFolder) {
  const TempDir dir;
  SessionParams p;
  p.db = dir / "k.db";
  p.scene = two_tokens(dir);
  p.image_dir = dir / "img";
  p.reply_dir = dir / "replies";
  Session s(p);
  EXPECT_TRUE(s.notices().empty());
  const dialogue::Turn taught = s.hear("this is a green large square");
  EXPECT_TRUE(taught.acted) << taught.reply;
  s.say(taught.reply);
  EXPECT_EQ(s.store().cloud().pushes().size(), 1u);
  const dialogue::Turn unknown = s.hear("touch the blue circle");
  EXPECT_NE(unknown.reply.find("unknown word 'blue'"), std::string::npos) << unknown.reply;
  s.say(unknown.reply);
  const dialogue::Turn touched = s.hear("touch the green square");
  EXPECT_NE(touched.reply.find("I touched green_large_square"), std::string::npos) << touched.reply;
  EXPECT_EQ(s.replies_spoken(), 2);
  const speech::Audio reply = speech::read_wav(dir / "replies" / "reply_001.wav");
  EXPECT_GT(reply.seconds(), 0.3);
  EXPECT_FALSE(std::filesystem::exists(dir / "replies" / "reply_002.wav"));
  EXPECT_EQ(s.recording_summary(), "");
  // What it was taught stays in the store: another session answers from it.
  SessionParams q = p;
  q.reply_dir.clear();
  Session again(q);
  EXPECT_EQ(again.store().cloud().pushes().size(), 1u);
  again.say("nothing is spoken");
  EXPECT_EQ(again.replies_spoken(), 0);
}

TEST_F(RobotSession, RecordsItsMotionsWhenAsked) {
  const TempDir dir;
  SessionParams p;
  p.db = dir / "k.db";
  p.scene = two_tokens(dir);
  p.watching.record = dir / "frames";
  p.watching.fps = 5.0;
  Session s(p);
  s.hear("this is a green large square");
  const dialogue::Turn touched = s.hear("touch the green square");
  EXPECT_TRUE(touched.acted) << touched.reply;
  EXPECT_NE(s.recording_summary().find("frames recorded to " + (dir / "frames").string()), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "frame_00000.png"));
}

TEST_F(RobotSession, BadParametersAreNamedAndCreateNothing) {
  const TempDir dir;
  SessionParams p;
  p.db = dir / "k.db";
  p.predictor = "oracle";
  RIS_EXPECT_THROW_MSG(Session{p}, InputError, "oracle");
  p = {};
  p.db = dir / "k.db";
  p.watching.view = true;
  RIS_EXPECT_THROW_MSG(Session{p}, InputError, "watching.view");
  EXPECT_FALSE(std::filesystem::exists(dir / "k.db"));
  p.watching.view = false;
  p.scene = "random:x";
  RIS_EXPECT_THROW_MSG(Session{p}, InputError, "random:x");
  p.scene = (dir / "none.json").string();
  RIS_EXPECT_THROW_MSG(Session{p}, InputError, "none.json");
}

TEST(SessionParams, RoundTripThroughJson) {
  SessionParams p;
  p.db = "/tmp/k.db";
  p.predictor = "enhanced";
  p.predictor_config.enhanced.omega_max = 0.5;
  p.scene = "random:3";
  p.confirm = true;
  p.image_dir = "img";
  p.reply_dir = "replies";
  p.speak = Speak::automatic;
  p.watching.record = "motion.mp4";
  p.watching.fps = 10.0;
  const SessionParams q = SessionParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.speak, Speak::automatic);
  EXPECT_EQ(q.predictor_config.enhanced.omega_max, 0.5);
  EXPECT_EQ(q.watching.record, std::filesystem::path("motion.mp4"));
  RIS_EXPECT_THROW_MSG(SessionParams::from_json({{"speak", "loud"}}), InputError, "session.speak");
}

}  // namespace
}  // namespace ris::robot
