#include "paint/frame_encoding.h"

#include <cassert>
#include <cstring>

namespace locshade::paint {
namespace {

std::uint32_t pixelAt(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

void appendRun(std::string& out, std::uint32_t count, std::uint32_t pixel) {
  const char le[4] = {static_cast<char>(count & 0xFF), static_cast<char>((count >> 8) & 0xFF),
                      static_cast<char>((count >> 16) & 0xFF),
                      static_cast<char>((count >> 24) & 0xFF)};
  out.append(le, 4);
  // the pixel's four bytes as they lie in memory: R, G, B, A
  out.append(reinterpret_cast<const char*>(&pixel), 4);
}

}  // namespace

std::string_view encodingName(FrameEncoding encoding) {
  return encoding == FrameEncoding::Runs ? "runs" : "raw";
}

std::string encodeFrame(std::span<const std::uint8_t> rgba, FrameEncoding wanted,
                        FrameEncoding& used) {
  assert(rgba.size() % 4 == 0);
  const std::size_t pixels = rgba.size() / 4;
  used = FrameEncoding::Raw;
  if (wanted == FrameEncoding::Runs && pixels > 0) {
    std::string out;
    out.reserve(64 * 1024);
    const std::size_t limit = rgba.size();  // beyond it raw is smaller
    const std::uint8_t* p = rgba.data();
    std::uint32_t current = pixelAt(p);
    std::uint32_t count = 1;
    for (std::size_t i = 1; i < pixels && out.size() < limit; ++i) {
      const std::uint32_t next = pixelAt(p + 4 * i);
      if (next == current && count < 0xFFFFFFFFu) {
        ++count;
        continue;
      }
      appendRun(out, count, current);
      current = next;
      count = 1;
    }
    if (out.size() < limit) {
      appendRun(out, count, current);
      if (out.size() < limit) {
        used = FrameEncoding::Runs;
        return out;
      }
    }
  }
  return std::string(reinterpret_cast<const char*>(rgba.data()), rgba.size());
}

}  // namespace locshade::paint
