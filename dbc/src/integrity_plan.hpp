// Internal: binds an IntegritySpec to a message's signals and a registered scheme.
#pragma once

#include <string>

#include "zeus/dbc/model.hpp"

namespace zeus::dbc::detail {

// Fills `plan`; returns an empty string or an error naming the message, signal or scheme.
std::string resolve_integrity(const Message& message, const IntegritySpec& spec,
                              IntegrityPlan& plan);

}  // namespace zeus::dbc::detail
