// zeusd's rt/tf_static end to end, with real processes: zeus-calib writes a result naming its
// frames and the zeusd entry that takes it; zeusd publishes its transforms once at start-up; a
// DDS reader and a client that join seconds later still get them (transient local) with the
// numbers of the file; zeusctl tf shows them; zeusd's MCAP recording holds them and they
// decode; a bad entry stops zeusd with its file:line:col.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "../mcap/node_mcap.hpp"
#include "support/bench.hpp"
#include "support/test_keys.hpp"
#include "zeus/client/client.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/keys.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"
#include "zeus/testing/command.hpp"
#include "zeus/testing/matrix4.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;
using Matrix = zeus::testing::Matrix4;
using zeus::testing::max_difference;
using zeus::testing::multiply;
using zeus::testing::run_command;

// A camera looking along the LIDAR's x axis, as ACFR's rig: T_lidar_camera as ACFR writes it.
constexpr const char* kAcfrCsv = "roll,pitch,yaw,x,y,z\n-1.69,-0.02,-1.49,0.0623,0.0107,-0.1736\n";
// The LIDAR's mount on the car: 1.2 m ahead, 1.9 m up, turned 0.2 rad left (quaternion of
// yaw 0.2 written to 12 digits, as a user would paste it).
constexpr double kMountYaw = 0.2;
const std::string kMountEntry =
    "  - {parent: base_link, child: velodyne, translation_m: [1.2, 0.0, 1.9], rotation_xyzw: [0, "
    "0, 0.099833416647, 0.995004165278]}\n";

std::string missing() {
  std::string m = Bench::missing_binaries();
  for (const char* name : {"zeus-calib", "zeusctl"})
    if (binary(name).empty()) m += std::string(m.empty() ? "" : ", ") + name;
  return m;
}

Matrix mount_matrix() {
  const double c = std::cos(kMountYaw), s = std::sin(kMountYaw);
  return {{{c, -s, 0, 1.2}, {s, c, 0, 0}, {0, 0, 1, 1.9}, {0, 0, 0, 1}}};
}

// A 4x4 of zeus-calib's file, read with yaml-cpp here (not through zeusd's reader).
Matrix matrix_in(const std::filesystem::path& file, const std::string& key) {
  const YAML::Node rows = YAML::LoadFile(file.string())[key];
  Matrix m{};
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c < 4; ++c) m[r][c] = rows[r][c].as<double>();
  return m;
}

struct Calibration {
  std::filesystem::path file;
  std::string entry;    // what zeus-calib prints for zeusd.yaml
  Matrix camera_lidar;  // T_camera_lidar as the file holds it
  Matrix lidar_camera;  // T_lidar_camera
};

// zeus-calib turns ACFR's form into its result naming the drivers' frames, then prints the
// zeusd entry taking it.
Calibration calibrate(const std::filesystem::path& dir) {
  Calibration c;
  c.file = dir / "calib" / "extrinsics.yaml";
  std::filesystem::create_directories(c.file.parent_path());
  std::ofstream(dir / "acfr.csv") << kAcfrCsv;
  const std::string calib = binary("zeus-calib").string();
  const auto made = run_command(calib + " convert '" + (dir / "acfr.csv").string() +
                                "' --to yaml --camera-frame front --lidar-frame velodyne --out '" +
                                c.file.string() + "' 2>&1");
  EXPECT_EQ(made.status, 0) << made.out;
  const auto entry = run_command(calib + " convert '" + c.file.string() + "' --to zeusd 2>&1");
  EXPECT_EQ(entry.status, 0) << entry.out;
  c.entry = entry.out;
  c.camera_lidar = matrix_in(c.file, "T_camera_lidar");
  c.lidar_camera = matrix_in(c.file, "T_lidar_camera");
  return c;
}

client::ClientConfig client_config(const Bench& bench) {
  client::ClientConfig c;
  c.name = "tf-listener";
  c.dds.domain_id = bench.domain();
  c.supervisor_socket = (bench.dir() / "zeusd.sock").string();
  return c;
}

TEST(ZeusdTfStatic, ALateJoinerGetsTheCalibrationAndLooksUpAnyPairOfFrames) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  const Calibration cal = calibrate(test_dir("tf-static-calibration"));
  // zeusd picks T_lidar_camera for parent LIDAR, child camera, by the file's own frame names.
  EXPECT_NE(cal.entry.find("  - {parent: velodyne, child: front, from: \"" +
                           std::filesystem::absolute(cal.file).lexically_normal().string() + "\"}"),
            std::string::npos)
      << cal.entry;
  BenchOptions options;
  options.extra_yaml = "transforms:\n" + kMountEntry + cal.entry;
  const std::int64_t before_ns = hal::realtime_ns();
  Bench bench("tf-static", options);
  EXPECT_NE(bench.zeusd().log().find(
                "tf_static_published count=2 frames=base_link->velodyne,velodyne->front"),
            std::string::npos)
      << bench.zeusd().log();
  // This zeusd runs no sensor driver, so the camera's frame, the tree's only leaf, is named as
  // stamped by nobody (the LIDAR's is inner: it holds the camera).
  EXPECT_NE(bench.zeusd().log().find("tf_frame_without_driver frame=front "), std::string::npos)
      << bench.zeusd().log();
  EXPECT_EQ(bench.zeusd().log().find("tf_frame_without_driver frame=velodyne"), std::string::npos)
      << bench.zeusd().log();
  std::this_thread::sleep_for(1s);  // everyone below joins after zeusd's only write

  // A plain DDS reader with ROS 2's static listener QoS: one sample, from a writer that keeps
  // it (reliable, transient local, keep last 1), of ROS 2's type.
  interface::DdsConfig dds;
  dds.domain_id = bench.domain();
  const interface::Entity participant(interface::create_participant(dds));
  const auto qos = interface::static_transform_qos();
  interface::Reader<interface::TFMessage> reader(participant.get(), interface::topics::kTfStatic,
                                                 qos.get());
  std::vector<interface::StaticTransform> received;
  std::int64_t stamp_ns = 0;
  int samples = 0;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (samples == 0 && std::chrono::steady_clock::now() < deadline) {
    reader.take([&](const interface::TFMessage& m, const dds_sample_info_t&) {
      ++samples;
      received = interface::from_wire(m);
      if (m.transforms._length > 0)
        stamp_ns = interface::to_ns(m.transforms._buffer[0].header.stamp);
    });
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(samples, 1) << "a late joiner got no tf_static";
  std::this_thread::sleep_for(500ms);
  reader.take([&](const interface::TFMessage&, const dds_sample_info_t&) { ++samples; });
  EXPECT_EQ(samples, 1) << "zeusd writes its transforms once";
  EXPECT_GE(stamp_ns, before_ns);
  EXPECT_LE(stamp_ns, hal::realtime_ns() - 1'000'000'000);  // stamped at start-up, not now
  {
    dds_instance_handle_t writer = 0;
    ASSERT_EQ(dds_get_matched_publications(reader.handle(), &writer, 1), 1);
    dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader.handle(), writer);
    ASSERT_NE(e, nullptr);
    EXPECT_STREQ(e->type_name, "tf2_msgs::msg::dds_::TFMessage_");
    dds_durability_kind_t durability{};
    dds_reliability_kind_t reliability{};
    dds_duration_t blocking = 0;
    dds_history_kind_t history{};
    int32_t depth = 0;
    ASSERT_TRUE(dds_qget_durability(e->qos, &durability));
    ASSERT_TRUE(dds_qget_reliability(e->qos, &reliability, &blocking));
    ASSERT_TRUE(dds_qget_history(e->qos, &history, &depth));
    EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);
    EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE);
    EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
    EXPECT_EQ(depth, 1);
    dds_builtintopic_free_endpoint(e);
  }
  ASSERT_EQ(received.size(), 2u);
  EXPECT_EQ(received[0].parent, "base_link");
  EXPECT_EQ(received[0].child, "velodyne");
  EXPECT_LT(max_difference(received[0].transform.matrix(), mount_matrix()), 1e-9);
  EXPECT_EQ(received[1].parent, "velodyne");
  EXPECT_EQ(received[1].child, "front");
  EXPECT_LT(max_difference(received[1].transform.matrix(), cal.lidar_camera), 1e-9);

  // The client: the calibration back through zeusd equals the file's T_camera_lidar, and the
  // camera's pose on the car is the chain through the LIDAR.
  client::Client car(client_config(bench));
  ASSERT_TRUE(car.wait_for_static_transforms(10s));
  EXPECT_EQ(car.static_transforms().size(), 2u);
  const auto camera_lidar = car.lookup_transform("front", "velodyne");
  ASSERT_TRUE(camera_lidar);
  EXPECT_LT(max_difference(camera_lidar->matrix(), cal.camera_lidar), 1e-9);
  const auto base_camera = car.lookup_transform("base_link", "front");
  ASSERT_TRUE(base_camera);
  EXPECT_LT(max_difference(base_camera->matrix(), multiply(mount_matrix(), cal.lidar_camera)),
            1e-9);
  EXPECT_FALSE(car.lookup_transform("base_link", "rear_camera"));

  // zeusctl tf lists them and looks one up.
  const std::string zeusctl = binary("zeusctl").string() + " --domain " +
                              std::to_string(bench.domain()) + " --socket '" +
                              (bench.dir() / "zeusd.sock").string() + "'";
  const auto list = run_command(zeusctl + " tf 2>&1");
  EXPECT_EQ(list.status, 0) << list.out;
  EXPECT_NE(list.out.find("tf_static   2 transforms"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("base_link -> velodyne\n    translation [1.2000, 0.0000, 1.9000] m"),
            std::string::npos)
      << list.out;
  const auto lookup = run_command(zeusctl + " tf front velodyne 2>&1");
  EXPECT_EQ(lookup.status, 0) << lookup.out;
  const Matrix& m = cal.camera_lidar;
  EXPECT_NE(lookup.out.find(fmt::format("[{:12.9f} {:12.9f} {:12.9f} {:12.9f}]", m[0][0], m[0][1],
                                        m[0][2], m[0][3])),
            std::string::npos)
      << lookup.out;
  const auto unknown = run_command(zeusctl + " tf base_link rear_camera 2>&1");
  EXPECT_EQ(unknown.status, 1) << unknown.out;
  EXPECT_NE(unknown.out.find("no chain of zeusd's transforms joins base_link and rear_camera"),
            std::string::npos)
      << unknown.out;
}

TEST(ZeusdTfStatic, TheMcapRecordingHoldsTheTransformsAndTheyDecode) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  std::string why;
  const auto modules = zeus::testing::mcap_node_modules(why);
  if (modules.empty()) GTEST_SKIP() << why;
  const Calibration cal = calibrate(test_dir("tf-static-mcap-calibration"));
  const auto mcap = test_dir("tf-static-mcap-recording") / "mcap";
  std::filesystem::remove_all(mcap);
  BenchOptions options;
  options.extra_yaml = "transforms:\n" + kMountEntry + cal.entry;
  options.zeusd_args = {"--record-mcap", mcap.string()};
  Bench bench("tf-static-mcap", options);
  std::this_thread::sleep_for(2s);
  bench.zeusd().signal(SIGTERM);
  ASSERT_EQ(bench.zeusd().exit_code(20s).value_or(-1), 0) << bench.zeusd().log();
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(mcap))
    if (entry.path().extension() == ".mcap") files.push_back(entry.path());
  ASSERT_FALSE(files.empty()) << "no .mcap in " << mcap;
  std::string report;
  ASSERT_EQ(zeus::testing::check_mcap(modules, files, mcap / "check.json", report), 0) << report;
  const auto summary = nlohmann::json::parse(report);
  // Published before the recorder joined: it is in the file because the writer keeps it.
  EXPECT_EQ(summary["topics"].value(interface::topics::kTfStatic, 0), 1) << report;
  const auto& transforms = summary["first"][interface::topics::kTfStatic]["transforms"];
  ASSERT_EQ(transforms.size(), 2u) << report;
  EXPECT_EQ(transforms[0]["header"]["frame_id"], "base_link");
  EXPECT_EQ(transforms[0]["child_frame_id"], "velodyne");
  EXPECT_NEAR(transforms[0]["transform"]["translation"]["x"].get<double>(), 1.2, 1e-12);
  EXPECT_NEAR(transforms[0]["transform"]["rotation"]["z"].get<double>(), std::sin(kMountYaw / 2),
              1e-9);
  EXPECT_EQ(transforms[1]["header"]["frame_id"], "velodyne");
  EXPECT_EQ(transforms[1]["child_frame_id"], "front");
  const auto& t = transforms[1]["transform"]["translation"];
  EXPECT_NEAR(t["x"].get<double>(), cal.lidar_camera[0][3], 1e-9);
  EXPECT_NEAR(t["y"].get<double>(), cal.lidar_camera[1][3], 1e-9);
  EXPECT_NEAR(t["z"].get<double>(), cal.lidar_camera[2][3], 1e-9);
}

// Secured: zeusd's permissions let it publish rt/tf_static, an observer's let it read them.
TEST(ZeusdTfStatic, OnASecuredLinkZeusdPublishesAndAnObserverReads) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  const TestKeys keys("tf-static");
  BenchOptions options;
  options.identity = keys.zeusd();
  options.extra_yaml = "transforms:\n" + kMountEntry;
  const auto identity = keys.issue("dash", interface::keys::Role::kObserver);
  {
    Bench bench("tf-static-secured", options);
    auto config = client_config(bench);
    config.dds.identity = identity.string();
    client::Client dash(config);
    ASSERT_TRUE(dash.wait_for_static_transforms(15s))
        << dash.security_diagnosis() << bench.zeusd().log();
    const auto mount = dash.lookup_transform("base_link", "velodyne");
    ASSERT_TRUE(mount);
    EXPECT_LT(max_difference(mount->matrix(), mount_matrix()), 1e-9);
  }
}

// zeusd itself refuses a bad entry before it opens anything, naming the place.
TEST(ZeusdTfStatic, ABadEntryStopsZeusdWithItsFileLineAndColumn) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  const auto dir = test_dir("tf-static-bad");
  const auto config = dir / "zeusd.yaml";
  std::ofstream(config) << "vehicle:\n  profile: " << ZEUS_SOURCE_DIR
                        << "/daemon/profiles/zeus_dbw.yaml\n"
                           "link: {unsecured_anyone_may_command: true}\n"
                           "transforms:\n"
                           "  - {parent: base_link, child: lidar, translation_m: [1, 0, 2], "
                           "rotation_xyzw: [0, 0, 0, 1]}\n"
                           "  - {parent: lidar, child: base_link, translation_m: [0, 0, 0], "
                           "rotation_xyzw: [0, 0, 0, 1]}\n";
  const auto r =
      run_command(binary("zeusd").string() + " --check --config '" + config.string() + "' 2>&1");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(config.string() +
                       ":6:28: transforms[1].child: a cycle (child -> parent): base_link -> "
                       "lidar -> base_link (base_link)"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace zeus::itest
