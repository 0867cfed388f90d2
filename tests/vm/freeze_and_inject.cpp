// zeus-vm-freeze-inject BUS ECU_PID DBC MESSAGE FRAMES_FILE [TIMEOUT_S]
//
// Injects one report frame "from the ECU" with a valid rolling counter. FRAMES_FILE has one
// cansend frame per counter value (line N = counter N, as `zeus-dbc encode --counter N` prints
// it). The ECU keeps sending MESSAGE, so an extra frame would repeat a counter one cycle later
// (a counter fault, not the driver override under test): this waits for the ECU's next MESSAGE
// frame, freezes the ECU (SIGSTOP, confirmed in /proc), takes the newest counter seen, then
// execs `cansend IFACE <frame for counter+1>`. Prints what it chose on stderr.
// Exit: cansend's status; 1 no frame / ECU not frozen in time; 2 bad arguments.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "zeus/can/open_bus.hpp"
#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/parser.hpp"

namespace {

using namespace std::chrono_literals;

bool is_stopped(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto paren = text.rfind(')');  // the command name may contain spaces
  return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] == 'T';
}

// A positive whole number, or an error naming the argument and the value.
long number(const std::string& text, const char* what) {
  long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value <= 0) {
    throw std::invalid_argument(std::string(what) + ": '" + text + "' is not a positive number");
  }
  return value;
}

// cansend's absolute path, found before the timed part: a PATH search on the guest's 9p root
// is a round trip to the host per directory.
std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate = dirs.substr(start, end - start) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  throw std::runtime_error(name + " not found in PATH (apt-get install can-utils)");
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

int run(int argc, char** argv) {
  if (argc < 6) {
    std::cerr << "usage: zeus-vm-freeze-inject BUS ECU_PID DBC MESSAGE FRAMES_FILE [TIMEOUT_S]\n";
    return 2;
  }
  const std::string bus_uri = argv[1];
  const pid_t ecu = static_cast<pid_t>(number(argv[2], "ECU_PID"));
  const auto parsed = zeus::dbc::parse_file(argv[3]);
  if (!parsed) {
    std::cerr << parsed.error_message() << "\n";
    return 2;
  }
  const zeus::dbc::Message* message = parsed.value().find_message(argv[4]);
  const auto counter_index = message ? message->signal_index("Counter") : std::nullopt;
  if (!counter_index) {
    std::cerr << argv[3] << ": no message '" << argv[4] << "' with a Counter signal\n";
    return 2;
  }
  const auto frames = read_lines(argv[5]);
  const auto modulo = std::size_t{1} << message->signals[*counter_index].length;
  if (frames.size() != modulo) {
    std::cerr << argv[5] << ": " << frames.size() << " lines, need one per counter value ("
              << modulo << ")\n";
    return 2;
  }
  const auto timeout = std::chrono::seconds(argc > 6 ? number(argv[6], "TIMEOUT_S") : 10);

  const std::string cansend = find_in_path("cansend");
  auto bus = zeus::can::open_bus(bus_uri);
  const zeus::can::CanFilter only[] = {zeus::can::CanFilter::standard(message->id)};
  bus->set_filters(only);
  const auto first = bus->receive(timeout);
  if (!first) {
    std::cerr << "no " << message->name << " frame on " << bus_uri << "\n";
    return 1;
  }
  ::kill(ecu, SIGSTOP);
  auto last = *first;
  const auto until = std::chrono::steady_clock::now() + 2s;
  while (!is_stopped(ecu)) {
    if (std::chrono::steady_clock::now() > until) {
      std::cerr << "ECU pid " << ecu << " did not stop\n";
      return 1;
    }
    std::this_thread::sleep_for(100us);
  }
  // Frames it sent before it stopped are queued already: the newest counter wins.
  while (const auto more = bus->receive(0ns)) last = *more;
  const auto counter = zeus::dbc::extract_raw(*message, *counter_index, last.payload());
  const std::string& frame = frames[(counter + 1) % modulo];
  const std::string iface = bus_uri.substr(bus_uri.find(':') + 1);
  std::cerr << "ECU frozen after " << message->name << " counter " << counter << "; cansend "
            << iface << " " << frame << "\n";
  bus.reset();
  ::execl(cansend.c_str(), "cansend", iface.c_str(), frame.c_str(), static_cast<char*>(nullptr));
  std::perror(cansend.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // bad arguments, bus errors
    std::cerr << "zeus-vm-freeze-inject: " << e.what() << "\n";
    return 2;
  }
}
