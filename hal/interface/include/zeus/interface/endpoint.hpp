// RAII typed DDS writers and readers over the generated C types.
#pragma once

#include <dds/dds.h>

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "zeus/hal/priority_mutex.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/messages.hpp"

namespace zeus::interface {

// Owns one DDS entity; deleting it deletes its children (participant -> readers, writers).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }
  void reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }
  dds_entity_t get() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

// Throws DdsError if `rc` is a negative Cyclone return code.
dds_entity_t check_dds(dds_entity_t rc, std::string_view what);

dds_entity_t create_topic(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                          const std::string& name);

template <class T>
class Writer {
 public:
  Writer(dds_entity_t participant, const std::string& topic, const dds_qos_t* qos)
      : topic_name_(topic) {
    const dds_entity_t t = create_topic(participant, TypeSupport<T>::descriptor(), topic);
    writer_ = Entity(
        check_dds(dds_create_writer(participant, t, qos, nullptr), "dds_create_writer " + topic));
  }
  // Serializes and sends; returns false (never throws) if Cyclone refused, e.g. a reliable
  // writer timing out on a full history.
  bool write(const T& sample) const { return dds_write(writer_.get(), &sample) == DDS_RETCODE_OK; }
  std::uint32_t matched_readers() const {
    dds_publication_matched_status_t s{};
    dds_get_publication_matched_status(writer_.get(), &s);
    return s.current_count;
  }
  dds_entity_t handle() const { return writer_.get(); }
  const std::string& topic_name() const { return topic_name_; }

 private:
  std::string topic_name_;
  Entity writer_;
};

// Events a reader can report from Cyclone's listener thread. Given at construction, enabled by
// start(): callbacks usually use the object that owns the reader, which must exist first
// (transient-local data can arrive the moment the reader is created).
struct ReaderEvents {
  std::function<void()> data_available;
  std::function<void(const dds_liveliness_changed_status_t&)> liveliness_changed;
  std::function<void(const dds_requested_deadline_missed_status_t&)> deadline_missed;
};

class ReaderBase {
 public:
  ReaderBase(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
             const std::string& topic, const dds_qos_t* qos, ReaderEvents events);
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;
  ~ReaderBase();
  // Deletes the DDS reader (waiting for a running listener callback); derived readers call it
  // first so their members outlive every callback.
  void close() { reader_.reset(); }
  // Installs the listener, then delivers whatever arrived before it.
  void start();
  dds_entity_t handle() const { return reader_.get(); }
  std::uint32_t matched_writers() const;
  const std::string& topic_name() const { return topic_name_; }

 private:
  static void on_data(dds_entity_t reader, void* self);
  static void on_liveliness(dds_entity_t reader, dds_liveliness_changed_status_t s, void* self);
  static void on_deadline(dds_entity_t reader, dds_requested_deadline_missed_status_t s,
                          void* self);

  std::string topic_name_;
  ReaderEvents events_;
  Entity reader_;
};

// Samples a reader deserialises into, kept between takes: Cyclone reuses a sample's sequence
// and string buffers when they are large enough, so a stream of 2-7 MB clouds or images costs
// one copy per sample instead of a fresh allocation, a copy and a free (what the loaned take
// did: a 2.1 MB cloud round trip took 5.1 ms instead of 3.0 ms).
class SampleSlots {
 public:
  static constexpr int kCount = 16;
  explicit SampleSlots(const dds_topic_descriptor_t* descriptor);
  ~SampleSlots();
  SampleSlots(const SampleSlots&) = delete;
  SampleSlots& operator=(const SampleSlots&) = delete;
  void** get() { return slots_; }
  hal::PriorityMutex& mutex() { return mutex_; }

 private:
  const dds_topic_descriptor_t* descriptor_;
  void* slots_[kCount] = {};
  hal::PriorityMutex mutex_;
};

// take(fn) hands every pending valid sample to fn(const T&, const dds_sample_info_t&); the
// sample is valid for the duration of the call (the reader's slots are reused). Thread-safe:
// takes from several threads are serialised, so fn must not take from the same reader again.
// Returns how many were delivered.
template <class T>
class Reader : public ReaderBase {
 public:
  Reader(dds_entity_t participant, const std::string& topic, const dds_qos_t* qos,
         ReaderEvents events = {})
      : ReaderBase(participant, TypeSupport<T>::descriptor(), topic, qos, std::move(events)),
        slots_(std::make_unique<SampleSlots>(TypeSupport<T>::descriptor())) {}
  ~Reader() { close(); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  template <class Fn>
  int take(Fn&& fn) const {
    constexpr int kBatch = SampleSlots::kCount;
    std::lock_guard lock(slots_->mutex());
    int delivered = 0;
    for (;;) {
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(handle(), slots_->get(), infos, kBatch, kBatch);
      if (n <= 0) return delivered;
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        fn(*static_cast<const T*>(slots_->get()[i]), infos[i]);
        ++delivered;
      }
      if (n < kBatch) return delivered;
    }
  }

 private:
  std::unique_ptr<SampleSlots> slots_;
};

}  // namespace zeus::interface
