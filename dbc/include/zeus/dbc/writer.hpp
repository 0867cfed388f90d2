// Database -> DBC text, such that parse(write(db)) == db for every database the parser yields.
#pragma once

#include <filesystem>
#include <string>

#include "zeus/dbc/model.hpp"
#include "zeus/dbc/result.hpp"

namespace zeus::dbc {

std::string write_string(const Database& database);
Result<void> write_file(const Database& database, const std::filesystem::path& path);

}  // namespace zeus::dbc
