// Private: the native MJPEG-over-HTTP reader behind `mjpeg:http://...` URIs.
#pragma once

#include <memory>
#include <string>

#include "zeus/camera/camera.hpp"

namespace zeus::camera {

std::unique_ptr<FrameSource> open_mjpeg_http(const std::string& uri, const std::string& url);

}  // namespace zeus::camera
