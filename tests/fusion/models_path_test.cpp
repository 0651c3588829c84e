// The third-party robot models the scene tests use are reachable from the build, or the
// tests that need them skip (or fail under CONTACTFUSION_REQUIRE_MODELS=1).
#include <gtest/gtest.h>

#include <fstream>

#include "test_utils.hpp"

namespace contactfusion {
namespace {

TEST(RobotModelsTest, SharedRobotsAreFound) {
  CF_ROBOT_MODEL(panda, "franka_panda/panda.urdf");
  CF_ROBOT_MODEL(reference, "franka_panda/fk_reference.json");
  CF_ROBOT_MODEL(iiwa, "kuka_iiwa/model.urdf");
  CF_ROBOT_MODEL(allegro, "allegro_hand/allegro_hand_description_right.urdf");
  for (const std::string& path : {panda, reference, iiwa, allegro}) EXPECT_TRUE(std::ifstream(path).good()) << path;
}

}  // namespace
}  // namespace contactfusion
