// libFuzzer target: the yaml and db.xml calibration parsers must reject, never crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "zeus/lidar/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (int format = 0; format < 2; ++format) {
    try {
      const zeus::lidar::Calibration c =
          format == 0 ? zeus::lidar::parse_calibration_yaml(text, "fuzz.yaml")
                      : zeus::lidar::parse_calibration_db_xml(text, "fuzz.xml");
      (void)c.rings();
    } catch (const zeus::lidar::CalibrationError&) {
    }
  }
  return 0;
}
