// Reading input files so that a directory, a missing or unreadable path and a read error
// (EIO from /proc/self/mem, a vanished device) are errors with the system's reason, never
// read as an empty file.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "zeus/dbc/result.hpp"

namespace zeus::dbc {

// The whole file; errors read "PATH: reason".
Result<std::string> read_text_file(const std::filesystem::path& path);

// Opens `in` for reading PATH line by line. Read errors later throw std::ios_base::failure
// (badbit is in the exception mask); describe_read_failure turns one into "PATH: reason".
Result<void> open_text_file(const std::filesystem::path& path, std::ifstream& in);
std::string describe_read_failure(const std::filesystem::path& path,
                                  const std::ios_base::failure& failure);

}  // namespace zeus::dbc
