// Human-readable names for the codes on the wire (logs, zeusctl, replies).
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "zeus/interface/messages.hpp"

namespace zeus::interface {

// A participant GUID as 32 lowercase hex digits: the identity of a client on the link.
std::string to_string(const dds_guid_t& guid);

const char* to_string(Gear gear);
// Accepts P|R|N|D and park|reverse|neutral|drive (any case).
std::optional<Gear> gear_from_string(std::string_view text);

const char* to_string(RequestKind kind);
std::optional<RequestKind> request_kind_from_code(std::uint8_t code);

}  // namespace zeus::interface
