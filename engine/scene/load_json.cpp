#include "scene/load_json.h"

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "scene/load.h"

namespace locshade::scene::detail {

namespace {

constexpr std::size_t kGlbHeader = 12;  // magic, version, length
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;

std::string tooLong(std::size_t start, std::size_t end) {
  return "a JSON string of " + std::to_string(end - start) + " bytes at byte " +
         std::to_string(start) + " exceeds the cap of " + std::to_string(kMaxJsonStringBytes);
}

std::uint32_t read32(std::span<const unsigned char> bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, sizeof value);
  return value;
}

// Chunk `index` (0 JSON, 1 BIN) at byte `at`: its header and data must lie
// inside the file. Sets `next` to the byte after it.
std::optional<std::string> glbChunkProblem(std::span<const unsigned char> glb, int index,
                                           std::size_t at, std::size_t& next) {
  const std::string chunk = "GLB chunk " + std::to_string(index);
  const std::string size = " (file " + std::to_string(glb.size()) + " bytes)";
  if (glb.size() - at < 8)
    return chunk + ": header at byte " + std::to_string(at) + " cut off" + size;
  const std::uint32_t length = read32(glb, at);
  const std::uint32_t type = read32(glb, at + 4);
  const std::string named = chunk + (index == 0 ? " (JSON)" : " (BIN)");
  if (length > glb.size() - at - 8) {  // 64-bit: no wrap at 0xFFFFFFFF
    return named + ": chunkLength " + std::to_string(length) + " at byte " + std::to_string(at) +
           " overruns the file" + size;
  }
  if (index == 0 && type != kJsonChunk) {
    char hex[11];
    std::snprintf(hex, sizeof hex, "0x%08x", type);
    return chunk + ": type " + hex + " is not JSON (0x4e4f534a)";
  }
  if (index == 0 && length == 0) return named + ": is empty";
  if (index == 1 && length % 4 != 0) {
    return named + ": chunkLength " + std::to_string(length) + " is not a multiple of 4";
  }
  next = at + 8 + length;
  return std::nullopt;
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

std::optional<std::string> glbLayoutProblem(std::span<const unsigned char> glb) {
  if (glb.size() < kGlbHeader) {
    return "GLB of " + std::to_string(glb.size()) + " bytes is shorter than its 12-byte header";
  }
  const std::uint32_t version = read32(glb, 4);
  if (version != 2) {
    return "GLB header: version " + std::to_string(version) + " is not 2 (glTF 2.0)";
  }
  const std::uint32_t length = read32(glb, 8);
  if (length != glb.size()) {
    return "GLB header: length " + std::to_string(length) + " disagrees with the file size " +
           std::to_string(glb.size());
  }
  std::size_t next = 0;
  if (auto problem = glbChunkProblem(glb, 0, kGlbHeader, next)) return problem;
  if (next == glb.size()) return std::nullopt;  // no BIN chunk
  std::size_t end = 0;
  return glbChunkProblem(glb, 1, next, end);
}

}  // namespace locshade::scene::detail
