// The independent checker passes a bus recording of the real stack
// (zeus-vehicle-sim + zeusd + a commanding client on vbus, zeusd's own --record file), and
// every fault planted into a copy of it is caught at its line with its rule. Faults that keep
// a valid frame are re-sealed with the checker's own CRC, so only the envelope rule can see
// them.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <functional>
#include <thread>

#include "support/bench.hpp"
#include "synth.hpp"
#include "zeus/envelope/checker.hpp"

namespace zeus::envelope {
namespace {

using namespace std::chrono_literals;
using test::frames_of;
using test::listing;

const std::filesystem::path kProfile =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/zeus_dbw.yaml";

// A drive of the real stack: engage, steer a sine while accelerating to 5 m/s, lose the client
// (SIGKILL), safe stop to standstill and Park. Returns zeusd's recording.
std::filesystem::path record_a_drive() {
  itest::BenchOptions options;
  options.check_envelope = false;  // this test checks the recording itself, below
  itest::Bench bench("envelope-planted", options);
  auto commander =
      bench.start_commander("planted", {"--cruise", "5.0", "--accel", "1.0", "--rate-hz", "50"});
  EXPECT_TRUE(bench.wait_for_mode("ENGAGED", 15s)) << bench.zeusd().log();
  EXPECT_TRUE(
      bench.wait_for_sim([](const auto& s) { return s.value("speed_mps", 0.0) > 4.0; }, 20s))
      << bench.control().state().dump();
  std::this_thread::sleep_for(1s);
  commander->signal(SIGKILL);
  EXPECT_TRUE(bench.wait_for_sim([](const auto& s) { return s.value("gear", "") == "park"; }, 20s))
      << bench.control().state().dump();
  EXPECT_TRUE(bench.wait_for_mode("STANDBY", 10s)) << bench.zeusd().log();
  bench.stop_zeusd_and_check_envelope();
  return bench.recording();
}

struct Key {
  int line;
  std::string rule;
  auto operator<=>(const Key&) const = default;
};

std::set<Key> keys(const CheckSummary& s) {
  std::set<Key> out;
  for (const auto& v : s.violations) out.insert({v.line, v.rule});
  return out;
}

class PlantedFaults {
 public:
  PlantedFaults(const EnvelopeChecker& checker, Recording clean, std::filesystem::path dir)
      : checker_(checker),
        clean_(std::move(clean)),
        dir_(std::move(dir)),
        base_(keys(checker.check(clean_))) {
    // The latest reported speed before each frame.
    double speed = 0.0;
    for (const auto& f : clean_.frames) {
      const MessageDef* m = checker_.message_of(f);
      if (m != nullptr && m->name == "DBW_SpeedReport")
        speed = *checker_.physical(f, "VehicleSpeed");
      speed_before_.push_back(speed);
    }
  }

  const Recording& clean() const { return clean_; }
  double speed_at(std::size_t index) const { return speed_before_[index]; }

  // Active frames of `message` at more than `min_speed`.
  std::vector<std::size_t> active(const std::string& message, const std::string& active_signal,
                                  double min_speed) const {
    std::vector<std::size_t> out;
    for (const auto i : frames_of(checker_, clean_, message)) {
      if (*checker_.physical(clean_.frames[i], active_signal) == 1.0 && speed_at(i) > min_speed) {
        out.push_back(i);
      }
    }
    return out;
  }

  // Plants a fault into a copy of the clean recording, writes it, checks the file and expects
  // `rule` at the planted frame's line; every other new violation must be at the next frame of
  // the same message (the setpoint coming back from the planted one).
  void expect_caught(const std::string& name, std::size_t index, const std::string& rule,
                     const std::function<void(RecordedFrame&)>& plant) const {
    SCOPED_TRACE(name);
    Recording copy = clean_;
    plant(copy.frames[index]);
    const auto path = dir_ / ("planted-" + name + ".log");
    write_recording(path, copy);
    const auto summary = checker_.check(read_recording(path));
    const int line = static_cast<int>(index) + 1;
    std::set<int> allowed{line};
    for (std::size_t j = index + 1; j < copy.frames.size(); ++j) {
      if (copy.frames[j].id == copy.frames[index].id) {
        allowed.insert(static_cast<int>(j) + 1);
        break;
      }
    }
    bool found = false;
    for (const auto& k : keys(summary)) {
      if (base_.contains(k)) continue;
      if (k.line == line && k.rule == rule) found = true;
      EXPECT_TRUE(allowed.contains(k.line)) << "unexpected " << k.rule << " at line " << k.line;
    }
    EXPECT_TRUE(found) << "no " << rule << " at " << path.string() << ":" << line << "\n"
                       << listing(summary);
  }

 private:
  const EnvelopeChecker& checker_;
  Recording clean_;
  std::filesystem::path dir_;
  std::set<Key> base_;
  std::vector<double> speed_before_;
};

std::int16_t int16_at(const RecordedFrame& f) {
  return static_cast<std::int16_t>(f.data[0] | (f.data[1] << 8));
}

TEST(EnvelopeChecker, PassesARealRecordingAndCatchesEveryPlantedFault) {
  ZEUS_SKIP_UNLESS_BUILT(itest::Bench::missing_binaries());
  const auto path = record_a_drive();
  const auto checker = make_checker(kProfile);
  const Recording clean = read_recording(path);
  const auto clean_summary = checker.check(clean);
  EXPECT_TRUE(clean_summary.violations.empty())
      << "the real stack's recording " << path.string() << " is not clean:\n"
      << listing(clean_summary);
  EXPECT_GT(clean_summary.command_frames, 1000U);
  EXPECT_GT(clean_summary.report_frames, 1000U);
  EXPECT_EQ(clean_summary.foreign_frames, 0U);

  const PlantedFaults planted(checker, clean, path.parent_path());
  const auto steering = planted.active("DBW_SteeringCmd", "SteerCmdActive", 3.0);
  const auto accel = planted.active("DBW_AccelCmd", "LongCmdActive", 3.0);
  const auto gear = frames_of(checker, clean, "DBW_GearCmd");
  ASSERT_GT(steering.size(), 50U) << "the drive never steered at speed";
  ASSERT_GT(accel.size(), 50U);
  const std::size_t s = steering[steering.size() / 2];

  planted.expect_caught("crc-bit", s, "checksum", [](RecordedFrame& f) { f.data[7] ^= 0x04; });
  planted.expect_caught("counter-skip", accel[accel.size() / 2], "counter", [&](RecordedFrame& f) {
    checker.set_physical(f, "Counter", std::fmod(*checker.physical(f, "Counter") + 1, 16));
    checker.seal(f);
  });
  planted.expect_caught("steer-beyond-bound", s, "steer_angle", [&](RecordedFrame& f) {
    checker.set_physical(f, "SteerAngleCmd", 0.58);  // beyond 0.55, inside the DBC's +-1
    checker.seal(f);
  });
  planted.expect_caught("steer-rate", s, "steer_rate", [&](RecordedFrame& f) {
    // 4 steps' worth at the table's fastest rate: beyond what any speed allows in 10 ms.
    checker.set_physical(f, "SteerAngleCmd", *checker.physical(f, "SteerAngleCmd") + 0.024);
    checker.seal(f);
  });
  // A frame whose two angle bytes, swapped (Motorola order), still read as an angle inside
  // the bound but far from the last one.
  std::optional<std::size_t> swappable;
  for (const auto i : steering) {
    RecordedFrame f = clean.frames[i];
    const double before = int16_at(f) * 1e-4;
    std::swap(f.data[0], f.data[1]);
    const double after = int16_at(f) * 1e-4;
    if (std::fabs(after) < 0.5 && std::fabs(after - before) > 0.02) {
      swappable = i;
      break;
    }
  }
  ASSERT_TRUE(swappable.has_value()) << "no steering value whose swapped bytes stay in bounds";
  planted.expect_caught("byte-order", *swappable, "steer_rate", [&](RecordedFrame& f) {
    std::swap(f.data[0], f.data[1]);
    checker.seal(f);
  });
  planted.expect_caught("accel-jerk", accel[accel.size() / 3], "jerk", [&](RecordedFrame& f) {
    checker.set_physical(f, "AccelCmd", *checker.physical(f, "AccelCmd") + 0.5);
    checker.seal(f);
  });
  std::optional<std::size_t> moving_gear;
  for (const auto i : gear) {
    if (planted.speed_at(i) > 3.0) {
      moving_gear = i;
      break;
    }
  }
  ASSERT_TRUE(moving_gear.has_value());
  planted.expect_caught("gear-while-moving", *moving_gear, "gear_change", [&](RecordedFrame& f) {
    checker.set_physical(f, "GearRequest", 3);  // neutral at speed
    checker.seal(f);
  });
  const auto all_steering = frames_of(checker, clean, "DBW_SteeringCmd");
  const auto at = std::find(all_steering.begin(), all_steering.end(), s) - all_steering.begin();
  const std::int64_t previous_stamp =
      clean.frames[all_steering[static_cast<std::size_t>(at) - 1]].stamp_ns;
  planted.expect_caught("1ms-apart", s, "min_interval",
                        [&](RecordedFrame& f) { f.stamp_ns = previous_stamp + 1'000'000; });

  // Another sender's frame with zeusd's id (marked R in zeusd's recording) is not zeusd's:
  // counted as foreign, not checked against zeusd's envelope.
  Recording with_foreign = clean;
  RecordedFrame forged = clean.frames[s];
  forged.direction = Direction::kReceived;
  checker.set_physical(forged, "SteerAngleCmd", 0.9);
  checker.seal(forged);
  with_foreign.frames.insert(with_foreign.frames.begin() + static_cast<long>(s) + 1, forged);
  test::renumber(with_foreign);
  const auto foreign = checker.check(with_foreign);
  EXPECT_EQ(foreign.foreign_frames, 1U);
  EXPECT_EQ(foreign.violations.size(), clean_summary.violations.size()) << listing(foreign);
}

}  // namespace
}  // namespace zeus::envelope
