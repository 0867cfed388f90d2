// Identifies the sensor from its packets: HDL-64E by its lower-block flag (0xDDFF), the others
// by the product id in factory byte 1205. Product 0x21 is sent by HDL-32E and by early VLP-16
// firmware; the two differ in packet duration (12 x 46.08 us vs 12 x 110.592 us), so 0x21 needs
// a second consecutive packet.
#pragma once

#include <optional>
#include <string>

#include "zeus/lidar/model.hpp"
#include "zeus/lidar/packet.hpp"

namespace zeus::lidar {

class ModelDetector {
 public:
  // Feeds one decoded packet; returns the model once known (then keeps returning it).
  std::optional<Model> observe(const DataPacket& packet);
  std::optional<Model> model() const { return model_; }
  // Why detection has not succeeded yet (e.g. an unknown product id), empty otherwise.
  const std::string& problem() const { return problem_; }

 private:
  std::optional<Model> model_;
  std::optional<std::uint32_t> previous_0x21_us_;
  std::string problem_;
};

}  // namespace zeus::lidar
