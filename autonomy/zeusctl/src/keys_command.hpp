// `zeusctl keys`: the certificates and signed documents of a secured link (init, issue,
// revoke), made through zeus/interface/keys.hpp.
#pragma once

namespace zeus::zeusctl {

// argv[0] is "keys". Returns the exit status (0 ok, 1 refused, 3 usage).
int run_keys(int argc, char** argv);

}  // namespace zeus::zeusctl
