#pragma once
// SHA-256 of a file or of bytes (FIPS 180-4), for the report's input hashes.
#include <filesystem>
#include <string>
#include <string_view>

namespace locshade::io {

std::string sha256Hex(std::string_view bytes);
// Throws locshade::Error when the file cannot be read.
std::string sha256File(const std::filesystem::path& path);

}  // namespace locshade::io
