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

}  // namespace
}  // namespace zeus::daemon
