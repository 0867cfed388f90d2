// zeusd's recording marks its own frames T and received ones R (candump -x's marks), and the
// result still reads back with zeus_dbc's candump reader (so zeus-can replay and canplayer
// take it): a reader can tell what zeusd sent from another sender using zeusd's ids.
#include "zeus/daemon/bus_recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "zeus/dbc/candump.hpp"

namespace zeus::daemon {
namespace {

TEST(BusRecorder, MarksSentFramesTAndReceivedFramesR) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("zeus_bus_recorder_" + std::to_string(::getpid()) + ".log");
  BusRecorder recorder("bench");
  recorder.start(path);
  dbc::CanFrame report;
  report.id = 0x102;
  report.len = 2;
  report.data[0] = 0xAB;
  report.stamp_ns = 1'797'202'445'163'096'000;
  dbc::CanFrame command = report;
  command.id = 0x61;
  command.stamp_ns += 1'000;
  recorder.write(report, FrameOrigin::kReceived);
  recorder.write(command, FrameOrigin::kSent);
  recorder.stop();
  EXPECT_EQ(recorder.frames(), 2U);

  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(),
            "(1797202445.163096) bench 102#AB00 R\n"
            "(1797202445.163097) bench 061#AB00 T\n");

  std::istringstream again(text.str());
  dbc::CandumpReader reader(again, path.string());
  for (const std::uint32_t id : {0x102U, 0x61U}) {
    auto record = reader.next();
    ASSERT_TRUE(record.has_value());
    ASSERT_TRUE(record->ok()) << record->error_message();
    EXPECT_EQ(record->value().frame.id, id);
  }
  std::filesystem::remove(path);
}

// A disk that fills while recording (/dev/full: every write is ENOSPC): the flush says so
// once, naming the file and the reason, and the recorder is no longer active.
TEST(BusRecorder, AFailedWriteStopsTheRecordingAndSaysWhyOnce) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  BusRecorder recorder("bench");
  recorder.start("/dev/full");
  ASSERT_TRUE(recorder.active());
  dbc::CanFrame frame;
  frame.id = 0x102;
  frame.len = 2;
  for (int i = 0; i < 1000; ++i) recorder.write(frame, FrameOrigin::kReceived);
  const auto failed = recorder.flush();
  ASSERT_TRUE(failed.has_value());
  EXPECT_NE(failed->find("/dev/full: write failed after 1000 frames: No space left on device"),
            std::string::npos)
      << *failed;
  EXPECT_FALSE(recorder.active());
  EXPECT_FALSE(recorder.flush().has_value());
}

}  // namespace
}  // namespace zeus::daemon
