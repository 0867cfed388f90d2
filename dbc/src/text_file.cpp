#include "zeus/dbc/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

namespace zeus::dbc {

Result<void> open_text_file(const std::filesystem::path& path, std::ifstream& in) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Error{path.string() + ": " + std::strerror(EISDIR)};
  }
  errno = 0;
  in.open(path, std::ios::binary);
  if (!in) {
    const int err = errno != 0 ? errno : ENOENT;
    return Error{path.string() + ": cannot open: " + std::strerror(err)};
  }
  in.exceptions(std::ios::badbit);
  return {};
}

std::string describe_read_failure(const std::filesystem::path& path,
                                  const std::ios_base::failure& failure) {
  // libstdc++ carries the errno of the failed read(2) in the error code.
  const std::string reason = failure.code().category() == std::system_category() ||
                                     failure.code().category() == std::generic_category()
                                 ? failure.code().message()
                                 : std::string(failure.what());
  return path.string() + ": read error: " + reason;
}

Result<std::string> read_text_file(const std::filesystem::path& path) {
  std::ifstream in;
  if (auto opened = open_text_file(path, in); !opened) return opened.error();
  try {
    // read() rather than `<< rdbuf()`, which swallows the read's exception and so cannot tell
    // an empty file from a failed read.
    std::string text;
    char chunk[65536];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
      text.append(chunk, static_cast<std::size_t>(in.gcount()));
    }
    return text;
  } catch (const std::ios_base::failure& failure) {
    return Error{describe_read_failure(path, failure)};
  }
}

}  // namespace zeus::dbc
