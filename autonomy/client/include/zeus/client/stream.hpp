// One subscribed sensor stream. Samples are the ROS 2-compatible wire structs, handed out
// without copying (valid only during the callback / take function).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/qos.hpp"

namespace zeus::client {

template <class T>
class Stream {
 public:
  using Callback = std::function<void(const T&)>;

  Stream(dds_entity_t participant, const std::string& topic, Callback callback)
      : callback_(std::move(callback)) {
    const auto qos = interface::sensor_reader_qos();
    interface::ReaderEvents events;
    if (callback_) events.data_available = [this] { take(callback_); };
    reader_ =
        std::make_unique<interface::Reader<T>>(participant, topic, qos.get(), std::move(events));
    reader_->start();
  }

  // Poll: hands each pending sample to fn(const T&); returns how many.
  template <class Fn>
  int take(Fn&& fn) {
    const int n = reader_->take([&](const T& sample, const dds_sample_info_t&) { fn(sample); });
    received_ += static_cast<std::uint64_t>(n);
    return n;
  }

  std::uint64_t received() const { return received_; }
  std::uint32_t matched_publishers() const { return reader_->matched_writers(); }
  const std::string& topic() const { return reader_->topic_name(); }

 private:
  Callback callback_;
  std::atomic<std::uint64_t> received_{0};
  std::unique_ptr<interface::Reader<T>> reader_;
};

}  // namespace zeus::client
