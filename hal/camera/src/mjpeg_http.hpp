// Private: the native MJPEG-over-HTTP reader behind `mjpeg:http://...` URIs.
#pragma once

#include <memory>
#include <string>

#include "zeus/camera/camera.hpp"
#include "zeus/hal/uri.hpp"

namespace zeus::camera {

// `uri.rest` is the http://HOST[:PORT]/PATH URL; throws CameraError naming the URI.
std::unique_ptr<FrameSource> open_mjpeg_http(const hal::Uri& uri);

}  // namespace zeus::camera
