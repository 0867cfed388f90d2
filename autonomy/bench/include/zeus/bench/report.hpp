// The end of a bench run: the summary (printed and written as summary.json) and a PNG of the
// driven path over the map with the route and the events marked.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zeus/bench/observer.hpp"
#include "zeus/bench/stepper.hpp"

namespace zeus::bench {

struct RunFacts {
  double duration_s = 0;
  std::string stop_cause;
  std::string client_result;  // the client's exit and last line, or "not started"
  bool route_complete = false;
  std::vector<std::string> child_failures;
  std::optional<LockstepFigures> lockstep;  // --lockstep: zeus-sim's work, its real-time factor
};

// Lines of the summary table; also written to `json_path`.
std::vector<std::string> summarize(const Observer& observer, const RunFacts& facts,
                                   const std::filesystem::path& json_path);

// Draws the map (hal/sim/world's loader; none when `map` is empty or unreadable, which
// `problem` then says), the route, the driven path coloured by zeusd's mode and the events.
// Returns false (with `problem`) when nothing could be written.
bool plot_run(const Observer& observer, const std::optional<std::filesystem::path>& map,
              const std::filesystem::path& png, std::string& problem);

}  // namespace zeus::bench
