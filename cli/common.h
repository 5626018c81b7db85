#pragma once
// What locshade-replay's commands share: exit codes, error printing with the
// program's prefix, CLI11's parse errors said the same way (with a
// did-you-mean), and parsers for option values.
#include <CLI/CLI.hpp>

#include "render/view.h"

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace locshade::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // the device, the file system, anything else
constexpr int kExitInvalid = 2;  // invalid input or usage

// The program name printed before messages ("locshade-replay" unless set;
// `name` must outlive every call).
void setProgramName(const char* name);
// "locshade-replay: error: <message>" on stderr.
void printError(std::string_view message);
void printWarning(std::string_view message);

// The exit code for a CLI11 parse error after saying it (help and version
// print and exit 0; every other error is prefixed, names the option, offers
// the closest option for an unknown one and points to --help).
int handleParseError(const CLI::App& app, const CLI::ParseError& error);

// "WxH" such as 1280x720 (throws locshade::Error naming --size).
void parseSize(const std::string& text, std::uint32_t& width, std::uint32_t& height);

// --max-memory's value: bytes, or a number with K, M, G or T (binary
// multiples; "KiB", "MiB", "GiB", "TiB" and a trailing "B" also read), such as
// 4GiB, 512M, 1.5G. Throws locshade::Error naming `option` otherwise.
std::uint64_t parseMemorySize(std::string_view option, const std::string& text);

// `value` when it is one of `allowed`; else throws locshade::Error naming
// the option, the allowed values and the closest one.
std::string chooseFrom(std::string_view option, const std::string& value,
                       std::initializer_list<std::string_view> allowed);

// --up's value: "auto" (nullopt: detected from the scene) or "y" / "z"
// (throws locshade::Error naming --up otherwise).
std::optional<render::UpAxis> parseUpAxis(const std::string& text);

// Runs a command body, turning locshade::Error and other exceptions into
// printed errors and exit codes.
template <class Body>
int guarded(Body&& body);

}  // namespace locshade::cli

#include "error.h"

namespace locshade::cli {

template <class Body>
int guarded(Body&& body) {
  try {
    return body();
  } catch (const Error& e) {
    printError(e.what());
    return e.kind() == Error::Kind::InvalidInput ? kExitInvalid : kExitFailure;
  } catch (const std::exception& e) {
    printError(e.what());
    return kExitFailure;
  }
}

}  // namespace locshade::cli
