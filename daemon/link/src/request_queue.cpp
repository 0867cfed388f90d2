#include "zeus/link/request_queue.hpp"

#include <algorithm>

namespace zeus::link {

bool is_stop(safety::Request type) {
  return type == safety::Request::kEstop || type == safety::Request::kDisengage ||
         type == safety::Request::kDisarm;
}

namespace {

// The order take() serves requests in (class 0 first): the strongest stop first, then the rest.
constexpr int kClasses = 4;
int class_of(safety::Request type) {
  switch (type) {
    case safety::Request::kEstop:
      return 0;
    case safety::Request::kDisengage:
      return 1;
    case safety::Request::kDisarm:
      return 2;
    default:
      return 3;
  }
}

}  // namespace

RequestQueue::RequestQueue(Limits limits) : limits_(limits) {}

RequestQueue::Sender* RequestQueue::sender_slot(const std::string& id, std::int64_t now_ns) {
  auto it = senders_.find(id);
  if (it == senders_.end()) {
    if (senders_.size() >= limits_.senders) {
      auto victim = senders_.end();
      for (auto s = senders_.begin(); s != senders_.end(); ++s) {
        if (!s->second.waiting.empty()) continue;
        if (victim == senders_.end() || s->second.last_seen_ns < victim->second.last_seen_ns) {
          victim = s;
        }
      }
      if (victim == senders_.end()) return nullptr;  // every sender has requests waiting
      senders_.erase(victim);
    }
    it = senders_.emplace(id, Sender{}).first;
  }
  it->second.last_seen_ns = std::max(it->second.last_seen_ns, now_ns);
  return &it->second;
}

RequestQueue::Lookup RequestQueue::lookup(const std::string& sender, std::uint64_t request_id,
                                          std::int64_t now_ns) {
  const auto it = senders_.find(sender);
  if (it == senders_.end()) return {};
  Sender& s = it->second;
  s.last_seen_ns = std::max(s.last_seen_ns, now_ns);
  if (const auto a = s.answers.find(request_id); a != s.answers.end()) {
    return {Seen::kAnswered, a->second};
  }
  for (const auto& w : s.waiting) {
    if (w.request_id == request_id) return {Seen::kPending, std::nullopt};
  }
  return {};
}

bool RequestQueue::admit(const std::string& sender, std::int64_t now_ns) {
  Sender* s = sender_slot(sender, now_ns);
  if (s == nullptr) {
    ++dropped_;
    return false;
  }
  if (s->tokens < 0.0) {
    s->tokens = limits_.burst;
  } else if (now_ns > s->refilled_ns) {
    const double elapsed_s = static_cast<double>(now_ns - s->refilled_ns) / 1e9;
    s->tokens = std::min(limits_.burst, s->tokens + elapsed_s * limits_.new_per_second);
  }
  s->refilled_ns = std::max(s->refilled_ns, now_ns);
  if (s->tokens < 1.0) {
    ++dropped_;
    return false;
  }
  s->tokens -= 1.0;
  return true;
}

bool RequestQueue::offer(IncomingRequest request) {
  Sender* s = sender_slot(request.client_id, request.received_mono_ns);
  if (s == nullptr || s->waiting.size() >= limits_.pending_per_sender) {
    ++dropped_;
    return false;
  }
  s->waiting.push_back(std::move(request));
  return true;
}

std::vector<IncomingRequest> RequestQueue::take(std::size_t max) {
  std::vector<IncomingRequest> out;
  if (max == 0 || senders_.empty()) return out;
  // Senders in round-robin order, starting where the last take() left off.
  std::vector<Sender*> order;
  order.reserve(senders_.size());
  auto start = senders_.lower_bound(next_start_);
  if (start == senders_.end()) start = senders_.begin();
  for (auto it = start; it != senders_.end(); ++it) order.push_back(&it->second);
  for (auto it = senders_.begin(); it != start; ++it) order.push_back(&it->second);
  const std::string first_key = start->first;
  for (int cls = 0; cls < kClasses; ++cls) {
    bool took = true;
    while (took && out.size() < max) {
      took = false;
      for (Sender* s : order) {
        if (out.size() >= max) break;
        const auto w = std::find_if(s->waiting.begin(), s->waiting.end(),
                                    [&](const auto& r) { return class_of(r.request) == cls; });
        if (w == s->waiting.end()) continue;
        out.push_back(std::move(*w));
        s->waiting.erase(w);
        took = true;
      }
    }
  }
  // The next take() starts after this one's first sender, so each gets to be first in turn.
  if (!out.empty()) {
    const auto after = senders_.upper_bound(first_key);
    next_start_ = after == senders_.end() ? std::string() : after->first;
  }
  return out;
}

void RequestQueue::remember(const std::string& sender, std::uint64_t request_id, Answer answer,
                            std::int64_t now_ns) {
  Sender* s = sender_slot(sender, now_ns);
  if (s == nullptr) return;  // full of senders with requests waiting: a resend will ask again
  if (!s->answers.contains(request_id)) {
    s->answer_order.push_back(request_id);
    if (s->answer_order.size() > limits_.replies_per_sender) {
      s->answers.erase(s->answer_order.front());
      s->answer_order.pop_front();
    }
  }
  s->answers[request_id] = std::move(answer);
}

std::size_t RequestQueue::pending() const {
  std::size_t n = 0;
  for (const auto& [id, s] : senders_) n += s.waiting.size();
  return n;
}

bool RequestQueue::stop_pending() const {
  for (const auto& [id, s] : senders_) {
    for (const auto& w : s.waiting) {
      if (is_stop(w.request)) return true;
    }
  }
  return false;
}

}  // namespace zeus::link
