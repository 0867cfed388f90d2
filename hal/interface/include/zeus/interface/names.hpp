// Human-readable names of DDS identities. (The codes on the wire are named by their C++ enums:
// safety::to_string for modes and requests, vehicle::to_string for gears.)
#pragma once

#include <dds/dds.h>

#include <string>

namespace zeus::interface {

// A participant GUID as 32 lowercase hex digits: the identity of a client on the link.
std::string to_string(const dds_guid_t& guid);

}  // namespace zeus::interface
