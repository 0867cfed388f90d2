#include "overlap_check.hpp"

#include <map>
#include <optional>
#include <unordered_map>

namespace zeus::dbc::detail {
namespace {

bool ranges_intersect(const MuxSelector& a, const MuxSelector& b) {
  for (const MuxRange& x : a.ranges) {
    for (const MuxRange& y : b.ranges) {
      if (x.low <= y.high && y.low <= x.high) return true;
    }
  }
  return false;
}

using Chain = std::vector<const MuxSelector*>;

// Two signals can be in the same frame unless, for some multiplexor on both their paths to the
// root, they need disjoint values of it (cascades included).
bool can_coexist(const Chain& a, const Chain& b) {
  for (const MuxSelector* x : a) {
    for (const MuxSelector* y : b) {
      if (x->multiplexor == y->multiplexor && !ranges_intersect(*x, *y)) return false;
    }
  }
  return true;
}

// A signal selected by exactly one value of one multiplexor that is itself not multiplexed:
// the plain `mN` case, indexed by (multiplexor, value) so that mutually exclusive signals on the
// same bits are never compared pairwise.
std::optional<std::uint64_t> simple_value(const Chain& chain) {
  if (chain.size() != 1 || chain[0]->ranges.size() != 1) return std::nullopt;
  const MuxRange& r = chain[0]->ranges[0];
  if (r.low != r.high) return std::nullopt;
  return r.low;
}

bool same_chain(const Chain& a, const Chain& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!(*a[k] == *b[k])) return false;
  }
  return true;
}

struct BitOccupants {
  std::optional<std::size_t> root;  // first unmultiplexed signal on this bit
  // multiplexor -> value -> first signal with that selector on this bit
  std::map<std::string_view, std::map<std::uint64_t, std::size_t>> simple;
  std::vector<std::size_t> general;  // first signal of each other selector chain on this bit
};

}  // namespace

void check_overlaps(const Message& m, const std::vector<std::vector<std::uint16_t>>& placed,
                    const std::function<void(std::size_t, std::string)>& report) {
  const std::size_t n = m.signals.size();
  std::unordered_map<std::string_view, std::size_t> by_name;
  for (std::size_t i = 0; i < n; ++i) by_name.emplace(m.signals[i].name, i);
  std::vector<Chain> chains(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Signal* cur = &m.signals[i];
    while (cur != nullptr && cur->mux && chains[i].size() <= n) {
      chains[i].push_back(&*cur->mux);
      const auto it = by_name.find(cur->mux->multiplexor);
      cur = it == by_name.end() ? nullptr : &m.signals[it->second];
    }
  }

  std::unordered_map<std::uint16_t, BitOccupants> bits;
  std::vector<std::size_t> reported_for(n, n);  // j that last reported against i: one per pair
  std::size_t reports = 0;
  // Reports j overlapping i; false once the cap is reached (the caller stops).
  const auto overlap = [&](std::size_t j, std::size_t i) {
    if (reported_for[i] == j) return true;
    reported_for[i] = j;
    if (reports == kMaxOverlapReports) {
      report(j, "message '" + m.name + "' has more overlapping signals; only the first " +
                    std::to_string(kMaxOverlapReports) + " are listed");
      ++reports;
      return false;
    }
    ++reports;
    report(j, "signal '" + m.signals[j].name + "' overlaps signal '" + m.signals[i].name +
                  "' in message '" + m.name + "'");
    return true;
  };
  for (std::size_t j = 0; j < n; ++j) {
    const Chain& chain = chains[j];
    const auto value = simple_value(chain);
    for (const std::uint16_t bit : placed[j]) {
      BitOccupants& at = bits[bit];
      if (at.root && !overlap(j, *at.root)) return;
      for (const auto& [multiplexor, values] : at.simple) {
        if (value && multiplexor == chain[0]->multiplexor) {
          const auto same = values.find(*value);
          if (same != values.end() && !overlap(j, same->second)) return;
          continue;
        }
        for (const auto& [v, i] : values) {
          if (can_coexist(chains[i], chain) && !overlap(j, i)) return;
        }
      }
      for (const std::size_t i : at.general) {
        if (can_coexist(chains[i], chain) && !overlap(j, i)) return;
      }
      if (chain.empty()) {
        if (!at.root) at.root = j;
      } else if (value) {
        at.simple[chain[0]->multiplexor].emplace(*value, j);
      } else {
        bool seen = false;
        for (const std::size_t i : at.general) seen = seen || same_chain(chains[i], chain);
        if (!seen) at.general.push_back(j);
      }
    }
  }
}

}  // namespace zeus::dbc::detail
