// zeusd's local stop socket: the operator's stop path that needs no DDS (a flood, a forger or a
// full participant-index range can keep an e-stop off the domain). An AF_UNIX
// stream socket, mode 0660 (owner and group: zeusd's user and its operators); one request line
// per connection, one reply line back, then zeusd closes it:
//   request  "estop\n" | "disengage\n" | "reset\n" | "id\n"
//   reply    "accepted <MODE>\n" | "refused <MODE> <reason>\n" | "id <participant GUID>\n" |
//            "error <message>\n"
// estop/disengage/reset are requests to the safety core like the DDS ones (reset needs no
// lease here: whoever can open the socket is an operator on zeusd's machine); "id" names
// zeusd's DDS participant, so a client on the same machine binds to the right supervisor.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace zeus::interface {

// Where zeusd listens by default for `domain` (zeusd's link.stop_socket: auto, and zeusctl's
// default): $XDG_RUNTIME_DIR/zeus/zeusd-<domain>.sock when XDG_RUNTIME_DIR is set (a user's own
// zeusd), else /run/zeusd/zeusd-<domain>.sock (the system's: zeusd.service's
// RuntimeDirectory=zeusd).
std::filesystem::path default_stop_socket(std::uint32_t domain);

// The verbs zeusd takes; nullopt for anything else.
enum class LocalVerb : std::uint8_t { kEstop, kDisengage, kReset, kId };
std::optional<LocalVerb> local_verb(std::string_view word);
const char* to_string(LocalVerb verb);

struct LocalReply {
  bool answered = false;  // a reply line arrived (else `error` says why not)
  bool accepted = false;
  std::string mode;    // supervisor mode after the request
  std::string reason;  // why refused
  std::string id;      // for "id"
  std::string error;   // could not connect / no reply / zeusd's "error ..." line
};

// Connects, sends `verb`, waits for the reply line (at most `timeout` in all). Never throws.
LocalReply local_request(const std::filesystem::path& socket, LocalVerb verb,
                         std::chrono::milliseconds timeout);

// zeusd's side: the reply lines.
std::string local_reply_line(bool accepted, std::string_view mode, std::string_view reason);
std::string local_id_line(std::string_view participant_id);
std::string local_error_line(std::string_view message);
// Parses one reply line (without its newline); tolerant of garbage (answered = false).
LocalReply parse_local_reply(std::string_view line);

}  // namespace zeus::interface
