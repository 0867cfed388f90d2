#include "zeus/safety/transitions.hpp"

namespace zeus::safety {

std::optional<Mode> next_mode(Mode from, Event event) {
  for (const Transition& t : kTransitions) {
    if (t.from == from && t.event == event) return t.to;
  }
  return std::nullopt;
}

Event event_of(Request request) {
  switch (request) {
    case Request::kArm:
      return Event::kArm;
    case Request::kDisarm:
      return Event::kDisarm;
    case Request::kEngage:
      return Event::kEngage;
    case Request::kDisengage:
      return Event::kDisengage;
    case Request::kReset:
      return Event::kReset;
    case Request::kEstop:
      return Event::kEstop;
  }
  return Event::kEstop;  // unreachable for valid enums; the most conservative meaning
}

}  // namespace zeus::safety
