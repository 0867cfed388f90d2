#include "actions.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <map>
#include <set>

namespace zeus::zeusctl {

namespace {

struct Range {
  double lo, hi;
  const char* unit;
};

const std::map<std::string_view, Verb>& simple_verbs() {
  static const std::map<std::string_view, Verb> kVerbs = {{"status", Verb::kStatus},
                                                          {"arm", Verb::kArm},
                                                          {"disarm", Verb::kDisarm},
                                                          {"engage", Verb::kEngage},
                                                          {"disengage", Verb::kDisengage},
                                                          {"reset", Verb::kReset},
                                                          {"estop", Verb::kEstop},
                                                          {"shell", Verb::kShell},
                                                          {"quit", Verb::kQuit},
                                                          {"exit", Verb::kQuit},
                                                          {"help", Verb::kHelp}};
  return kVerbs;
}

std::optional<double> to_number(const std::string& word) {
  double v = 0.0;
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

class Parser {
 public:
  Parser(const std::vector<std::string>& words, bool in_shell) : w_(words), shell_(in_shell) {}

  ParsedChain run() {
    ParsedChain out;
    while (i_ < w_.size() && out.error.empty()) {
      const std::size_t start = i_;
      Action a;
      out.error = one(a);
      for (std::size_t k = start; k < i_; ++k) a.text += (k > start ? " " : "") + w_[k];
      if (out.error.empty()) out.actions.push_back(a);
    }
    if (out.error.empty() && out.actions.empty()) out.error = "no action given";
    if (!out.error.empty()) out.actions.clear();
    return out;
  }

 private:
  std::string one(Action& a) {
    const std::string verb = w_[i_++];
    if (const auto it = simple_verbs().find(verb); it != simple_verbs().end()) {
      a.verb = it->second;
      const bool shell_only = a.verb == Verb::kQuit || a.verb == Verb::kHelp;
      if (shell_only && !shell_) return fmt::format("'{}' works only inside `zeusctl shell`", verb);
      if (a.verb == Verb::kShell && (shell_ || w_.size() != 1)) {
        return "'shell' must be the only action";
      }
      if (a.verb == Verb::kEstop || a.verb == Verb::kDisengage || a.verb == Verb::kReset) {
        return local(a, verb);
      }
      return {};
    }
    if (verb == "steer") return number(a, Verb::kSteer, verb, {-90.0, 90.0, "degrees"});
    if (verb == "accel") return number(a, Verb::kAccel, verb, {-15.0, 15.0, "m/s^2"});
    if (verb == "brake")
      return number(a, Verb::kBrake, verb, {0.0, 1.0, "fraction of full braking"});
    if (verb == "gear") {
      a.verb = Verb::kGear;
      if (i_ >= w_.size()) return "gear: expected P, R, N or D";
      const auto g = vehicle::parse_gear(w_[i_]);
      if (!g || *g == vehicle::Gear::kNone) {
        return fmt::format("gear: expected P, R, N or D, got '{}'", w_[i_]);
      }
      a.gear = *g;
      ++i_;
      return {};
    }
    if (verb == "hold") {
      if (i_ < w_.size() && w_[i_] == "--for") ++i_;  // `hold --for 3` or `hold 3`
      return number(a, Verb::kHold, "hold", {0.0, 3600.0, "seconds"});
    }
    if (verb == "watch") return watch(a);
    if (verb == "tf") return tf(a);
    return fmt::format("unknown action '{}'", verb);
  }

  static bool is_action(const std::string& word) {
    static const std::set<std::string_view> kOthers = {"steer", "accel", "brake", "gear",
                                                       "hold",  "watch", "tf"};
    return simple_verbs().contains(word) || kOthers.contains(word);
  }

  // `tf` or `tf PARENT CHILD` (two frame names, neither an action word).
  std::string tf(Action& a) {
    a.verb = Verb::kTf;
    if (i_ >= w_.size() || is_action(w_[i_])) return {};
    if (i_ + 1 >= w_.size() || is_action(w_[i_ + 1])) {
      return fmt::format("tf {}: expected two frames, PARENT CHILD (or none to list them all)",
                         w_[i_]);
    }
    a.tf_parent = w_[i_];
    a.tf_child = w_[i_ + 1];
    i_ += 2;
    return {};
  }

  std::string number(Action& a, Verb v, const std::string& name, Range r) {
    a.verb = v;
    if (i_ >= w_.size()) return fmt::format("{}: expected a value in {}", name, describe(r));
    const auto x = to_number(w_[i_]);
    if (!x) return fmt::format("{}: '{}' is not a number ({})", name, w_[i_], r.unit);
    if (*x < r.lo || *x > r.hi) {
      return fmt::format("{}: {} is outside {}", name, w_[i_], describe(r));
    }
    a.value = *x;
    ++i_;
    return {};
  }

  // `--local [--socket PATH]` after estop, disengage or reset.
  std::string local(Action& a, const std::string& verb) {
    if (i_ < w_.size() && w_[i_] == "--local") {
      a.local = true;
      ++i_;
      if (i_ < w_.size() && w_[i_] == "--socket") {
        if (i_ + 1 >= w_.size()) return verb + " --local --socket: expected a path";
        a.socket = w_[i_ + 1];
        i_ += 2;
      }
    } else if (i_ < w_.size() && w_[i_] == "--socket") {
      return verb + " --socket: only with --local";
    }
    return {};
  }

  std::string watch(Action& a) {
    a.verb = Verb::kWatch;
    while (i_ + 1 < w_.size() && (w_[i_] == "--rate" || w_[i_] == "--count")) {
      const auto x = to_number(w_[i_ + 1]);
      if (w_[i_] == "--rate") {
        if (!x || *x < 0.5 || *x > 50.0) {
          return fmt::format("watch --rate: '{}' is not in [0.5, 50] per second", w_[i_ + 1]);
        }
        a.watch_hz = *x;
      } else {
        if (!x || *x < 0 || *x > 1e6 || std::floor(*x) != *x) {
          return fmt::format("watch --count: '{}' is not a whole number >= 0", w_[i_ + 1]);
        }
        a.watch_count = static_cast<int>(*x);
      }
      i_ += 2;
    }
    if (i_ < w_.size() && (w_[i_] == "--rate" || w_[i_] == "--count")) {
      return fmt::format("watch {}: expected a value", w_[i_]);
    }
    return {};
  }

  static std::string describe(Range r) { return fmt::format("[{}, {}] {}", r.lo, r.hi, r.unit); }

  const std::vector<std::string>& w_;
  bool shell_;
  std::size_t i_ = 0;
};

}  // namespace

ParsedChain parse_actions(const std::vector<std::string>& words, bool in_shell) {
  return Parser(words, in_shell).run();
}

std::vector<std::string> split_words(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    const auto start = line.find_first_not_of(" \t\r\n", i);
    if (start == std::string_view::npos) break;
    const auto end = line.find_first_of(" \t\r\n", start);
    out.emplace_back(line.substr(start, end == std::string_view::npos ? end : end - start));
    i = end == std::string_view::npos ? line.size() : end;
  }
  return out;
}

const char* actions_help() {
  return "Actions (run in order, in one session; any may repeat):\n"
         "  status                  supervisor status and vehicle state, once\n"
         "  watch [--rate HZ] [--count N]   live view until Ctrl-C (or N refreshes)\n"
         "  arm | disarm | engage | disengage | reset | estop   requests to zeusd\n"
         "  estop|disengage|reset --local [--socket PATH]   the same through zeusd's local socket\n"
         "                          (no DDS: works when the domain is unreachable or full)\n"
         "  steer DEG               road-wheel angle, degrees, left positive\n"
         "  accel MPS2              acceleration m/s^2 (> 0 releases the brake)\n"
         "  brake FRACTION          0..1 of full braking (> 0 lifts a positive accel)\n"
         "  gear P|R|N|D            shift (zeusd allows it at standstill with the brake held)\n"
         "  hold --for S            keep the session (and its manual command) alive S seconds\n"
         "  tf [PARENT CHILD]       zeusd's static transforms (rt/tf_static), or the pose of\n"
         "                          CHILD in PARENT composed along them\n"
         "  shell                   read actions from stdin, one or more per line\n"
         "Once armed, zeusctl sends the manual command at 50 Hz until it disarms, disengages,\n"
         "stops or exits; `engage` sends it first (default: steer 0, brake 0.5, gear unchanged).\n"
         "Leaving while engaged (end of the chain, EOF, quit, Ctrl-C) disengages first.\n";
}

}  // namespace zeus::zeusctl
