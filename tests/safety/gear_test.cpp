// The gear rule for every frame as sent: gear frames repeat the request until the car reports
// the new gear, so while a shift is pending (request != reported gear) every step's actuation
// must stand still with the brake held and no propulsion, not only the step that changed it.
#include <gtest/gtest.h>

#include <cmath>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

// A profile shaped like zeus_dbw's: the gear frame leaves every step, the brake frame only
// every second one, so between two brake frames the ECU holds the older brake value.
constexpr std::uint32_t kGearId = 0x70;
constexpr std::uint32_t kBrakeId = 0x71;

class SplitEncoder final : public CommandEncoder {
 public:
  void encode(const Actuation& a, const TxTick& tick, FrameSink& sink) const override {
    dbc::CanFrame gear;
    gear.id = kGearId;
    gear.len = 8;
    gear.data[0] = static_cast<std::uint8_t>((a.enable ? 1 : 0) | (static_cast<int>(a.gear) << 1));
    sink.send(gear);
    if (tick.cycle % 2 != 0) return;
    dbc::CanFrame brake;
    brake.id = kBrakeId;
    brake.len = 8;
    brake.data[0] = a.enable ? 1 : 0;
    brake.data[1] = static_cast<std::uint8_t>(std::lround(friction_brake_mps2(Limits{}, a) * 50.0));
    sink.send(brake);
  }
};

class SplitDecoder final : public CommandDecoder {
 public:
  std::optional<DecodedCommand> decode(const dbc::CanFrame& f) const override {
    DecodedCommand d;
    if (f.id == kGearId) {
      d.values.push_back({TxQuantity::kEnable, static_cast<double>(f.data[0] & 1), 0.0});
      d.values.push_back({TxQuantity::kGear, static_cast<double>(f.data[0] >> 1), 0.0});
    } else if (f.id == kBrakeId) {
      d.values.push_back({TxQuantity::kEnable, static_cast<double>(f.data[0]), 0.0});
      d.values.push_back({TxQuantity::kBrakeDecel, f.data[1] / 50.0, 0.01 * (1.0 + 1e-9)});
    } else {
      return std::nullopt;
    }
    return d;
  }
};

// Engaged at standstill in Park with the brake at the hold value.
Rig parked_with_brake_held() {
  Rig rig;
  rig.report.gear = Gear::kPark;
  rig.to_engaged();
  const double hold = rig.config.limits.brake_hold_decel_mps2;
  for (int i = 0; i < 30; ++i) rig.tick(rig.command(0.0, 0.0, hold));
  EXPECT_DOUBLE_EQ(rig.out.actuation.brake_decel_mps2, hold);
  return rig;
}

// P -> D with the brake at 1.5, then the client releases the brake: unless the brake is held
// while the shift is pending, the ECU sees the gear request with the brake at 1.24-1.39 m/s^2.
TEST(Gear, APendingShiftKeepsTheBrakeHeldInEveryFrame) {
  Rig rig = parked_with_brake_held();
  const double hold = rig.config.limits.brake_hold_decel_mps2;
  rig.tick(rig.command(0.0, 0.0, hold, Gear::kDrive));
  ASSERT_EQ(rig.out.actuation.gear, Gear::kDrive);
  for (int i = 1; i <= 20; ++i) {
    const double release = std::max(0.0, hold - 0.1 * i);
    rig.tick(rig.command(0.0, 0.5, release));  // brake off, a little throttle
    const auto frames = decode(rig.out);
    ASSERT_TRUE(frames.has_value());
    ASSERT_EQ(frames->gear, Gear::kDrive) << i;  // still requested: the car reports Park
    EXPECT_GE(rig.out.actuation.brake_decel_mps2, hold) << i;
    EXPECT_GE(frames->brake_decel_mps2, hold - 0.02) << i;  // the frame's 1/50 resolution
    EXPECT_LE(rig.out.actuation.accel_mps2, 0.0) << i;
    EXPECT_TRUE(rig.out.actuation.brake_hold) << i;
  }
  // The car reports Drive: nothing pending, the client's brake release goes through.
  rig.report.gear = Gear::kDrive;
  for (int i = 0; i < 30; ++i) rig.tick(rig.command(0.0, 0.0, 0.0));
  EXPECT_EQ(rig.out.actuation.gear, Gear::kDrive);
  EXPECT_DOUBLE_EQ(rig.out.actuation.brake_decel_mps2, 0.0);
}

// A shift that starts in a step without a brake frame would go out while the ECU still holds
// the previous, lower brake frame (1.43-1.49 m/s^2 against 1.5). The newest brake frame on the bus
// must be at the hold.
TEST(Gear, AShiftStartsOnlyWithTheBrakeOnTheBusHeld) {
  const SplitEncoder encoder;
  const SplitDecoder decoder;
  for (int phase = 0; phase < 2; ++phase) {
    Rig rig;
    rig.config.encoder = &encoder;
    rig.config.decoder = &decoder;
    rig.config.tx_whitelist = {{kGearId, false, 8}, {kBrakeId, false, 8}};
    rig.report.gear = Gear::kPark;
    rig.to_engaged();
    for (int i = 0; i < phase; ++i) rig.tick(rig.command(0.0, 0.0, 0.0));
    const double hold = rig.config.limits.brake_hold_decel_mps2;
    double brake_on_bus = 0.0;
    bool shifted = false;
    // The client asks for Drive with the brake at the hold value from the start: the brake
    // ramps up at its rate and the shift waits for it.
    for (int i = 0; i < 40; ++i) {
      rig.tick(rig.command(0.0, 0.0, hold, Gear::kDrive));
      ASSERT_FALSE(rig.out.faults.any()) << phase << " " << i;
      Gear requested = Gear::kNone;
      for (const dbc::CanFrame& f : rig.out.frames) {
        if (f.id == kBrakeId) brake_on_bus = f.data[1] / 50.0;
        if (f.id == kGearId) requested = static_cast<Gear>(f.data[0] >> 1);
      }
      if (requested != Gear::kPark) {
        shifted = true;
        EXPECT_GE(brake_on_bus, hold - 0.01) << "phase " << phase << " step " << i;
      }
    }
    EXPECT_TRUE(shifted) << phase;
  }
}

TEST(Gear, APendingShiftFallsBackToTheReportedGearWhenTheCarMoves) {
  Rig rig = parked_with_brake_held();
  const double hold = rig.config.limits.brake_hold_decel_mps2;
  rig.tick(rig.command(0.0, 0.0, hold, Gear::kDrive));
  ASSERT_EQ(rig.out.actuation.gear, Gear::kDrive);
  rig.report.speed_mps = 1.0;  // rolling before the shift is done
  rig.tick(rig.command(0.0, 0.0, hold));
  EXPECT_EQ(rig.out.actuation.gear, Gear::kPark);
  ASSERT_FALSE(rig.out.clamps.empty());
  EXPECT_EQ(rig.out.clamps.begin()->bound, Bound::kGearNotAllowed);
  EXPECT_DOUBLE_EQ(rig.out.clamps.begin()->requested, static_cast<double>(Gear::kDrive));
  EXPECT_DOUBLE_EQ(rig.out.clamps.begin()->applied, static_cast<double>(Gear::kPark));
}

TEST(Gear, AShiftNeedsNoPropulsion) {
  Rig rig = parked_with_brake_held();
  const double hold = rig.config.limits.brake_hold_decel_mps2;
  for (int i = 0; i < 10; ++i) rig.tick(rig.command(0.0, 0.2, hold));
  ASSERT_GT(rig.out.actuation.accel_mps2, 0.0);
  rig.tick(rig.command(0.0, 0.2, hold, Gear::kDrive));
  EXPECT_EQ(rig.out.actuation.gear, Gear::kPark);
  rig.tick(rig.command(0.0, -0.5, hold, Gear::kDrive));  // accel back to <= 0 within its jerk
  for (int i = 0; i < 10 && rig.out.actuation.gear != Gear::kDrive; ++i) {
    rig.tick(rig.command(0.0, -0.5, hold, Gear::kDrive));
  }
  EXPECT_EQ(rig.out.actuation.gear, Gear::kDrive);
}

TEST(Gear, RequestingTheGearTheCarIsInIsNoShift) {
  Rig rig;
  rig.report.speed_mps = 10.0;
  rig.to_engaged();
  rig.tick(rig.command(0.0, 0.0, 0.0, Gear::kDrive));  // moving, brake off: no change anyway
  EXPECT_EQ(rig.out.actuation.gear, Gear::kDrive);
  EXPECT_TRUE(rig.out.clamps.empty());
}

}  // namespace
}  // namespace zeus::safety::test
