// Internal: finds signals of one message that share payload bits while they can be in the same
// frame. Work is linear in the signals' bits for the usual layouts (plain signals, one level of
// `mN` multiplexing) and the reports are capped per message, so a generated file with thousands
// of colliding signals gives a handful of errors, not millions.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "zeus/dbc/model.hpp"

namespace zeus::dbc::detail {

inline constexpr std::size_t kMaxOverlapReports = 10;

// placed[i]: the payload bits (little-endian linear numbering) of signal i, empty for a signal
// already reported as not fitting. report(j, text) is called for signal j, at most
// kMaxOverlapReports times plus once for a closing "more overlaps" note.
void check_overlaps(const Message& message, const std::vector<std::vector<std::uint16_t>>& placed,
                    const std::function<void(std::size_t, std::string)>& report);

}  // namespace zeus::dbc::detail
