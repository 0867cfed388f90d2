// The supervisor status sample: zeusd's side (StatusInputs) and the link's own (who commands,
// what was rejected, liveliness and deadline counts), within the IDL's bounds.
#pragma once

#include <string>

#include "link_inbox.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/link/daemon_link.hpp"

namespace zeus::link {

// Builds the sample (stamped now, frame_id = `self_id`) and writes it.
void write_supervisor_status(const interface::Writer<interface::SupervisorStatus>& writer,
                             const std::string& self_id, safety::Mode mode, const StatusInputs& in,
                             const LinkStatusView& link, const AdapterConfig& vehicle);

}  // namespace zeus::link
