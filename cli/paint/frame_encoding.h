#pragma once
// How a frame's pixels travel to the page (docs/painter-protocol.md, version
// 2, "Frame encodings"). A toon frame is a few flat tones over a flat
// background: as runs of equal pixels it is 1-7 % of its raw RGBA8 size
// (measured at 960x540: a bust 15 KB, LeePerrySmith 37 KB, textured
// CesiumMan 126-142 KB, against 2,074 KB raw), which the server encodes in
// one pass and the page decodes by filling runs, cheaper than copying 2 MB
// over loopback and into the browser's renderer. PNG at zlib level 1 costs
// 2.5 ms to encode here (report.json median_frame_write_ms) before the
// browser decodes it; raw stays for clients that ask for nothing else.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace locshade::paint {

enum class FrameEncoding {
  Raw,   // width × height × 4 bytes, RGBA8, top row first
  Runs,  // 8-byte records: uint32 little-endian count (≥ 1), then R, G, B, A
};

// The protocol's spelling ("raw", "runs").
std::string_view encodingName(FrameEncoding encoding);

// `rgba` (width × height × 4 bytes, top row first) as `wanted`, or raw when
// runs would not be smaller (more runs than pixels / 2: a noisy image). The
// encoding used is returned in `used`. Runs cover the image in row-major
// order and may cross rows; their counts sum to the pixel count.
std::string encodeFrame(std::span<const std::uint8_t> rgba, FrameEncoding wanted,
                        FrameEncoding& used);

}  // namespace locshade::paint
