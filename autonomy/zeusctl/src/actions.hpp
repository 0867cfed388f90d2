// The zeusctl action language: a chain of words, parsed before anything is sent, so a typo
// late in `arm engage steer 5 stear 0` is a usage error before the car is armed. The same
// parser reads the command line and each `zeusctl shell` line; steps may repeat.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/vehicle/gear.hpp"

namespace zeus::zeusctl {

enum class Verb {
  kStatus,
  kWatch,
  kArm,
  kDisarm,
  kEngage,
  kDisengage,
  kReset,
  kEstop,
  kSteer,  // value: degrees, road wheel, left positive
  kAccel,  // value: m/s^2
  kBrake,  // value: fraction 0..1 of full braking
  kGear,   // gear
  kHold,   // value: seconds
  kTf,     // zeusd's static transforms; with frames, the pose of one in the other
  kShell,
  kQuit,  // shell only
  kHelp,  // shell only
};

struct Action {
  Verb verb = Verb::kStatus;
  double value = 0.0;
  vehicle::Gear gear = vehicle::Gear::kNone;
  double watch_hz = 10.0;
  int watch_count = 0;  // 0 = until Ctrl-C
  // estop/disengage/reset --local [--socket PATH]: through zeusd's local socket, not DDS.
  bool local = false;
  std::string socket;  // "" = the session's --socket or the default for the domain
  std::string text;    // the words as typed, for messages
  // tf PARENT CHILD: the pose of CHILD in PARENT (both empty: list every transform).
  std::string tf_parent, tf_child;
};

struct ParsedChain {
  std::vector<Action> actions;
  std::string error;  // empty when the chain is valid
};

// words: everything after the global options. In the shell, `quit`/`help` are allowed and
// `shell` is not; on the command line it is the other way round.
ParsedChain parse_actions(const std::vector<std::string>& words, bool in_shell);
// Splits a shell line at blanks.
std::vector<std::string> split_words(std::string_view line);
// One line per action, for --help and the shell's `help`.
const char* actions_help();

}  // namespace zeus::zeusctl
