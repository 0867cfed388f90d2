// What a client refuses before sending, from the capabilities zeusd's status carries (pure).
#include <gtest/gtest.h>

#include "zeus/client/client.hpp"

namespace zeus::client {
namespace {

TEST(ClientCapabilities, ACommandTheCarCannotCarryOutIsNamedWithTheReason) {
  Capabilities gm;
  gm.vehicle_profile = "gm_global_a";
  gm.curvature_steering = true;
  Command shift;
  shift.gear = Gear::kDrive;
  const auto why = unsupported(shift, gm);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why,
            "gear: the vehicle profile gm_global_a has no gear command: the gear is not by wire "
            "(shift by hand)");
  Command torque;
  torque.torque_nm = 50.0;
  ASSERT_TRUE(unsupported(torque, gm));
  EXPECT_NE(unsupported(torque, gm)->find("no torque command"), std::string::npos);
  Command curve;
  curve.curvature_1pm = 0.01;
  EXPECT_EQ(unsupported(curve, gm), std::nullopt);
  gm.curvature_steering = false;
  EXPECT_NE(unsupported(curve, gm), std::nullopt);
  EXPECT_EQ(unsupported(Command{}, gm), std::nullopt);  // angle, acceleration, gear kept

  Capabilities dbw = gm;
  dbw.gear_by_wire = true;
  EXPECT_EQ(unsupported(shift, dbw), std::nullopt);
}

}  // namespace
}  // namespace zeus::client
