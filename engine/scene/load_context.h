#pragma once
// Internal to scene::load: the parsed tinygltf model plus the error helpers
// every conversion step shares. Not part of the engine's public face.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "text.h"  // quote(): names and URIs in messages

namespace locshade::scene::detail {

struct LoadContext {
  const tinygltf::Model& model;
  std::string file;                   // as the caller named it, for messages
  std::vector<std::string> refusals;  // why external URIs were refused (see FileGate)
  // Values decoded so far by readAccessor, held under kMaxTotalAccessorValues.
  mutable std::uint64_t accessorValues = 0;

  // Throws locshade::Error "<file>: <where>: <what>" (<where> and <what> abbreviated).
  [[noreturn]] void fail(const std::string& where, const std::string& what) const;

  // Checks 0 <= value < count for a reference to `array` (e.g. "accessors")
  // stored in field `where`; returns it as an index.
  std::size_t ref(int value, std::size_t count, const std::string& where, const char* array) const;

  // Checks that every value is finite, also as a 32-bit float (|v| <= FLT_MAX);
  // `where` names the field.
  void requireFinite(const std::vector<double>& values, const std::string& where) const;
};

// "meshes[3]"
std::string item(const char* array, std::size_t index);

// The value as text, for messages ("nan", "1e+30").
std::string number(double value);

// `text` with every run of more than kMaxMessageWord non-blank characters
// (a data: URI quoted by tinygltf or by us can be megabytes) cut to its start
// and "...(N characters)".
inline constexpr std::size_t kMaxMessageWord = 200;
std::string abbreviated(const std::string& text);

}  // namespace locshade::scene::detail
