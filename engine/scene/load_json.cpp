#include "scene/load_json.h"

#include <cstdint>
#include <cstring>

#include "scene/load.h"

namespace locshade::scene::detail {

namespace {

std::string tooLong(std::size_t start, std::size_t end) {
  return "a JSON string of " + std::to_string(end - start) + " bytes at byte " +
         std::to_string(start) + " exceeds the cap of " + std::to_string(kMaxJsonStringBytes);
}

}  // namespace

std::optional<std::string> jsonShapeProblem(std::span<const unsigned char> json) {
  int depth = 0;
  bool inString = false;
  bool escaped = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const unsigned char c = json[i];
    if (inString) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        inString = false;
        if (i - start > kMaxJsonStringBytes) return tooLong(start, i);
      }
    } else if (c == '"') {
      inString = true;
      start = i;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        return "JSON nesting deeper than " + std::to_string(kMaxJsonDepth) + " at byte " +
               std::to_string(i);
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  if (inString && json.size() - start > kMaxJsonStringBytes) return tooLong(start, json.size());
  return std::nullopt;
}

std::span<const unsigned char> glbJsonChunk(std::span<const unsigned char> glb) {
  constexpr std::size_t kHeader = 20;  // magic, version, length, chunk length, chunk type
  if (glb.size() < kHeader) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, glb.data() + 12, sizeof length);
  if (length > glb.size() - kHeader) return {};
  return glb.subspan(kHeader, length);
}

}  // namespace locshade::scene::detail
