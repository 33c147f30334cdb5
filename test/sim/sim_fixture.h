// The MuJoCo test fixture: every test starts with MuJoCo's message list empty and fails if MuJoCo warned.
#pragma once

#include <gtest/gtest.h>

#include "ris/sim/mujoco.h"

namespace ris::test {

class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override { sim::MujocoMessages::clear(); }
  void TearDown() override {
    for (const auto& w : sim::MujocoMessages::warnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
  }
};

}  // namespace ris::test
