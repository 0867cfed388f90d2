// A vector with a compile-time capacity: step() must not allocate, and every output list has a
// bound that the safety argument can rely on (a full list is reported, never grown).
#pragma once

#include <array>
#include <cstddef>

namespace zeus::safety {

template <class T, std::size_t N>
class FixedVector {
 public:
  static constexpr std::size_t kCapacity = N;

  // False (and nothing stored) when full; callers count the drop.
  bool push_back(const T& value) {
    if (size_ == N) return false;
    items_[size_++] = value;
    return true;
  }
  void clear() { size_ = 0; }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }
  const T& operator[](std::size_t i) const { return items_[i]; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }

 private:
  std::array<T, N> items_{};
  std::size_t size_ = 0;
};

}  // namespace zeus::safety
