// libFuzzer target: the whole glTF loading path (scene::loadFromMemory, which
// scene::load runs on a file's bytes): tinygltf's JSON and GLB parsing,
// external files through the containment gate, every accessor, image header
// and decode, nodes, skins, animations. Inputs starting with "glTF" take the
// GLB path. A locshade::Error is the expected answer to a bad file; any other
// exception, a crash, a leak or a sanitizer report is a finding.
//
// External URIs resolve inside a per-process temporary folder holding a few
// small files (the names are in gltf.dict), so the gate is fuzzed too:
//   buffer.bin (42 bytes: one triangle, 9 floats then 3 uint16 indices), image.png (a 2x2 PNG),
//   image.bmp (a 2x1 BMP), empty.bin (0 bytes), dir/ (a folder), link.bin -> /etc/hostname (a
//   symlink out, which must be refused).
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <system_error>

#include "error.h"
#include "scene/load.h"

namespace {

namespace fs = std::filesystem;

void writeFile(const fs::path& path, std::span<const unsigned char> bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// A 2x2 RGBA PNG.
constexpr std::array<unsigned char, 76> kPng = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52,
    0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x08, 0x06, 0x00, 0x00, 0x00, 0x72, 0xb6, 0x0d,
    0x24, 0x00, 0x00, 0x00, 0x13, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0xf8, 0xcf, 0xc0, 0xf0,
    0x1f, 0x0c, 0x81, 0x34, 0x08, 0x34, 0x00, 0x00, 0x49, 0x49, 0x09, 0x78, 0x9c, 0x51, 0x17, 0x92,
    0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

// A 2x1 24-bit BMP.
constexpr std::array<unsigned char, 62> kBmp = {
    0x42, 0x4d, 0x3e, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x36, 0x00, 0x00, 0x00, 0x28, 0x00,
    0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x18, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xff, 0x00, 0xff, 0x00, 0x00, 0x00};

fs::path makeFolder() {
  const fs::path folder =
      fs::temp_directory_path() / ("locshade-fuzz-gltf-" + std::to_string(::getpid()));
  fs::create_directories(folder / "dir");
  const std::array<float, 9> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::array<std::uint16_t, 3> indices = {0, 1, 2};
  std::array<unsigned char, sizeof positions + sizeof indices> buffer{};
  std::memcpy(buffer.data(), positions.data(), sizeof positions);
  std::memcpy(buffer.data() + sizeof positions, indices.data(), sizeof indices);
  writeFile(folder / "buffer.bin", buffer);
  writeFile(folder / "image.png", kPng);
  writeFile(folder / "image.bmp", kBmp);
  writeFile(folder / "empty.bin", {});
  std::error_code ec;
  fs::create_symlink("/etc/hostname", folder / "link.bin", ec);
  return folder;
}

struct Folder {
  fs::path path = makeFolder();
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // LOCSHADE_FUZZ_VERBOSE=1: say whether each input loaded, and why not (for seeds).
  static const bool verbose = std::getenv("LOCSHADE_FUZZ_VERBOSE") != nullptr;
  static const Folder folder;
  try {
    (void)locshade::scene::loadFromMemory(std::span<const unsigned char>(data, size), "fuzz.gltf",
                                          folder.path);
  } catch (const locshade::Error& e) {
    if (verbose) std::fprintf(stderr, "Error: %s\n", e.what());
    return 0;
  }
  if (verbose) std::fprintf(stderr, "loaded\n");
  return 0;
}
