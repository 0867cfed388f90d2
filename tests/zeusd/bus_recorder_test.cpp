// zeusd's recording marks its own frames T and received ones R (candump -x's marks), and the
// result still reads back with zeus_dbc's candump reader (so zeus-can replay and canplayer
// take it): a reader can tell what zeusd sent from another sender using zeusd's ids.
#include "zeus/daemon/bus_recorder.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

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

// A disk that fills while recording (/dev/full: every write is ENOSPC): the first flush after
// the writer thread found out says so once, naming the file and the reason, and the recorder
// is no longer active.
TEST(BusRecorder, AFailedWriteStopsTheRecordingAndSaysWhyOnce) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  BusRecorder recorder("bench");
  recorder.start("/dev/full");
  ASSERT_TRUE(recorder.active());
  dbc::CanFrame frame;
  frame.id = 0x102;
  frame.len = 2;
  for (int i = 0; i < 1000; ++i) recorder.write(frame, FrameOrigin::kReceived);
  // The first flush hands the lines over; the writer finds ENOSPC on its own thread.
  std::optional<std::string> failed;
  for (int tick = 0; tick < 2000 && !failed; ++tick) {
    failed = recorder.flush();
    if (!failed) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(failed.has_value());
  EXPECT_NE(failed->find("/dev/full: write failed after 1000 frames: No space left on device"),
            std::string::npos)
      << *failed;
  EXPECT_FALSE(recorder.active());
  EXPECT_FALSE(recorder.flush().has_value());
}

// A disk that stops taking writes (a FIFO whose reader reads nothing: write(2) blocks once
// the pipe is full) never holds the control thread: every flush returns, and once the writer
// is 16 MiB behind the recording ends and says why. Were flush to write itself, this test
// would hang at the first 64 KiB.
TEST(BusRecorder, AStalledDiskNeverBlocksTheFlush) {
  const auto fifo = std::filesystem::temp_directory_path() /
                    ("zeus_bus_recorder_fifo_" + std::to_string(::getpid()));
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // held open, never read
  ASSERT_GE(reader, 0) << std::strerror(errno);
  BusRecorder recorder("bench");
  recorder.start(fifo);
  dbc::CanFrame frame;
  frame.id = 0x102;
  frame.len = 8;
  std::optional<std::string> failed;
  std::uint64_t written = 0;
  while (!failed && written < 2'000'000) {
    for (int i = 0; i < 100; ++i, ++written) recorder.write(frame, FrameOrigin::kReceived);
    failed = recorder.flush();
  }
  ASSERT_TRUE(failed.has_value()) << written << " frames handed over, no failure";
  EXPECT_NE(failed->find("the disk fell more than 16 MiB behind"), std::string::npos) << *failed;
  EXPECT_FALSE(recorder.active());
  // Let the writer's blocked write(2) finish so stop() can join it.
  std::thread drain([reader] {
    ::fcntl(reader, F_SETFL, 0);
    char buffer[65536];
    while (::read(reader, buffer, sizeof buffer) > 0) {
    }
  });
  recorder.stop();
  drain.join();
  ::close(reader);
  std::filesystem::remove(fifo);
}

}  // namespace
}  // namespace zeus::daemon
