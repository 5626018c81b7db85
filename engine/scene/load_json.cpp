#include "scene/load_json.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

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

constexpr std::uint32_t kBinChunk = 0x004E4942;

std::string hexType(std::uint32_t type) {
  char hex[11];
  std::snprintf(hex, sizeof hex, "0x%08x", type);
  return hex;
}

// Chunk `index` at byte `at`: its header and data must lie inside the file;
// chunk 0 is a non-empty JSON chunk, a BIN chunk is 4-byte aligned, and only
// chunk 1 may be BIN (a GLB has at most one). Sets `type` and `next` (the
// byte after it).
std::optional<std::string> glbChunkProblem(std::span<const unsigned char> glb, std::size_t index,
                                           std::size_t at, bool binSeen, std::uint32_t& type,
                                           std::size_t& next) {
  const std::string chunk = "GLB chunk " + std::to_string(index);
  const std::string size = " (file " + std::to_string(glb.size()) + " bytes)";
  if (glb.size() - at < 8)
    return chunk + ": header at byte " + std::to_string(at) + " cut off" + size;
  const std::uint32_t length = read32(glb, at);
  type = read32(glb, at + 4);
  const std::string named = chunk + (type == kJsonChunk  ? " (JSON)"
                                     : type == kBinChunk ? " (BIN)"
                                                         : " (type " + hexType(type) + ")");
  if (length > glb.size() - at - 8) {  // 64-bit: no wrap at 0xFFFFFFFF
    return named + ": chunkLength " + std::to_string(length) + " at byte " + std::to_string(at) +
           " overruns the file" + size;
  }
  if (index == 0 && type != kJsonChunk)
    return chunk + ": type " + hexType(type) + " is not JSON (0x4e4f534a)";
  if (index == 0 && length == 0) return named + ": is empty";
  if (index > 0 && type == kJsonChunk)
    return named + ": a second JSON chunk (a GLB has exactly one, chunk 0)";
  if (index > 1 && type == kBinChunk)
    return named + (binSeen ? ": a second BIN chunk (a GLB has at most one, chunk 1)"
                            : ": the BIN chunk must be chunk 1, right after the JSON chunk");
  if (index > 0 && length % 4 != 0) {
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
  std::size_t at = kGlbHeader;
  bool bin = false;
  for (std::size_t index = 0; index == 0 || at < glb.size(); ++index) {
    std::uint32_t type = 0;
    if (auto problem = glbChunkProblem(glb, index, at, bin, type, at)) return problem;
    bin = bin || type == kBinChunk;
  }
  return std::nullopt;
}

std::optional<std::vector<unsigned char>> glbKnownChunks(std::span<const unsigned char> glb) {
  // The layout is checked (glbLayoutProblem): every chunk lies in the file.
  std::vector<std::pair<std::size_t, std::size_t>> kept;  // [begin, end) of JSON and BIN
  bool unknown = false;
  for (std::size_t at = kGlbHeader; at + 8 <= glb.size();) {
    const std::size_t end = at + 8 + read32(glb, at);
    const std::uint32_t type = read32(glb, at + 4);
    if (type == kJsonChunk || type == kBinChunk)
      kept.emplace_back(at, end);
    else
      unknown = true;
    at = end;
  }
  if (!unknown) return std::nullopt;
  const auto header = glb.first(kGlbHeader);
  std::vector<unsigned char> out(header.begin(), header.end());
  for (const auto& [begin, end] : kept) {
    const auto chunk = glb.subspan(begin, end - begin);
    out.insert(out.end(), chunk.begin(), chunk.end());
  }
  const auto total = static_cast<std::uint32_t>(out.size());
  std::memcpy(out.data() + 8, &total, sizeof total);
  return out;
}

std::optional<std::size_t> zeroByteStride(std::span<const unsigned char> json) {
  // A small structural walk: per open container, whether it is an object and
  // the key it was opened under; the byteStride of bufferViews[i] is the
  // member of an object at depth 3 whose array was opened under "bufferViews".
  struct Open {
    bool object;
    std::string key;
    std::size_t items = 0;  // arrays: elements begun
  };
  std::vector<Open> open;
  std::string lastString;
  bool inString = false, escaped = false, expectValue = false;
  std::size_t start = 0;
  const auto skipSpace = [&](std::size_t i) {
    while (i < json.size() &&
           (json[i] == ' ' || json[i] == '\t' || json[i] == '\n' || json[i] == '\r'))
      ++i;
    return i;
  };
  for (std::size_t i = 0; i < json.size(); ++i) {
    const unsigned char c = json[i];
    if (inString) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        inString = false;
        lastString.assign(json.begin() + static_cast<std::ptrdiff_t>(start) + 1,
                          json.begin() + static_cast<std::ptrdiff_t>(i));
        const std::size_t colon = skipSpace(i + 1);
        const bool isKey =
            !open.empty() && open.back().object && colon < json.size() && json[colon] == ':';
        if (!isKey) continue;
        if (lastString == "byteStride" && open.size() == 3 && !open[1].object &&
            open[1].key == "bufferViews") {
          const std::size_t value = skipSpace(colon + 1);
          const bool zero =
              value < json.size() && json[value] == '0' &&
              (value + 1 >= json.size() ||
               (json[value + 1] != '.' && json[value + 1] != 'e' && json[value + 1] != 'E' &&
                !(json[value + 1] >= '0' && json[value + 1] <= '9')));
          if (zero) return open[1].items - 1;
        }
        expectValue = true;
      }
    } else if (c == '"') {
      inString = true;
      start = i;
    } else if (c == '[' || c == '{') {
      std::string key = expectValue ? lastString : std::string();
      if (!open.empty() && !open.back().object) ++open.back().items;
      open.push_back({c == '{', std::move(key)});
      expectValue = false;
    } else if (c == ']' || c == '}') {
      if (!open.empty()) open.pop_back();
    } else if (c == ',') {
      expectValue = false;
    }
  }
  return std::nullopt;
}

}  // namespace locshade::scene::detail
