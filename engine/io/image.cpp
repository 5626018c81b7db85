#include "io/image.h"

#include <dlfcn.h>
#include <png.h>

#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>

#include "error.h"
#include "io/atomic_file.h"

namespace locshade::io {
namespace {

bool isExr(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr";
}

// ---- PNG: libpng directly -----------------------------------------------
// (OpenImageIO wrote them before; the settings are the same, and not linking
// it keeps its libraries out of every replay: io/exr_module.cpp.)

struct PngError {
  char message[256] = "unknown libpng error";
};

[[noreturn]] void onPngError(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof error->message, "%s", message);
  png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}  // the engine never prints

// RGBA8 sRGB, zlib level 1, no row filters (image.h has the measurements),
// an sRGB chunk (with gAMA and cHRM for readers that know only those).
// Only trivially destructible locals live here: libpng's errors longjmp.
bool encodePng(std::FILE* file, const ImageView& image, PngError& error) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, onPngError, onPngWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  const std::size_t stride = std::size_t{image.width} * 4;
  for (std::uint32_t y = 0; y < image.height; ++y)
    png_write_row(png, image.pixels.data() + y * stride);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

void writePng(const std::filesystem::path& path, const std::filesystem::path& temp,
              const ImageView& image) {
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (!file)
    throw Error("cannot write " + path.string() + ": cannot open " + temp.string(),
                Error::Kind::Runtime);
  PngError error;
  const bool encoded = encodePng(file, image, error);
  const bool closed = std::fclose(file) == 0;
  if (!encoded)
    throw Error("cannot write " + path.string() + ": " + error.message, Error::Kind::Runtime);
  if (!closed)
    throw Error("cannot write " + path.string() + ": closing " + temp.string() + " failed",
                Error::Kind::Runtime);
}

// ---- EXR: OpenImageIO, loaded on the first one ----------------------------

using WriteExr = int (*)(const char* path, const char* temp, std::uint32_t width,
                         std::uint32_t height, int isFloat, const std::uint8_t* pixels, char* error,
                         std::size_t errorSize);

WriteExr exrWriter() {
  static std::once_flag once;
  static WriteExr writer = nullptr;
  static std::string why;
  std::call_once(once, [] {
    // Never closed: the module stays for the process's life.
    void* module = dlopen(LOCSHADE_EXR_MODULE, RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      why = dlerror();
      return;
    }
    writer = reinterpret_cast<WriteExr>(dlsym(module, "locshade_write_exr"));
    if (!writer) why = dlerror();
  });
  if (!writer)
    throw Error(std::string("cannot write EXR frames: the OpenImageIO writer module ") +
                    LOCSHADE_EXR_MODULE + " could not be loaded (" + why +
                    "); rebuild with scripts/build.sh",
                Error::Kind::Runtime);
  return writer;
}

// Half-float RGBA (what a float frame holds): every channel checked finite
// once before the file is written, in every build (a half holds at most
// 65504; a brighter colour or a NaN from the GPU would be stored as such).
void requireFiniteHalves(const std::filesystem::path& path, const ImageView& image) {
  const std::size_t halves = std::size_t{image.width} * image.height * 4;
  for (std::size_t i = 0; i < halves; ++i) {
    std::uint16_t h = 0;
    std::memcpy(&h, image.pixels.data() + 2 * i, sizeof h);
    if ((h & 0x7C00u) != 0x7C00u) continue;  // exponent all ones: Inf or NaN
    const std::size_t pixel = i / 4;
    throw Error(path.string() + ": pixel (" + std::to_string(pixel % image.width) + ", " +
                    std::to_string(pixel / image.width) + ") channel " + std::to_string(i % 4) +
                    " is " +
                    ((h & 0x03FFu) != 0 ? "nan"
                     : (h & 0x8000u)    ? "-inf"
                                        : "+inf") +
                    " in half float, not finite (nothing written)",
                Error::Kind::Runtime);
  }
}

}  // namespace

void writeImage(const std::filesystem::path& path, const ImageView& image) {
  const bool exr = isExr(path);
  const std::size_t pixelCount = std::size_t{image.width} * image.height;
  if (image.pixels.size() != pixelCount * (image.isFloat ? 8u : 4u))
    throw Error("writeImage: pixel buffer size does not match " + std::to_string(image.width) +
                    "x" + std::to_string(image.height),
                Error::Kind::Runtime);
  if (!exr && image.isFloat)
    throw Error(path.string() + ": float frames can only be written as .exr",
                Error::Kind::InvalidInput);
  if (image.isFloat) requireFiniteHalves(path, image);
  const WriteExr writeExr = exr ? exrWriter() : nullptr;
  writeAtomically(path, [&](const std::filesystem::path& temp) {
    if (!exr) return writePng(path, temp, image);
    char error[512] = "";
    // The temporary keeps the real extension last so OIIO picks the format.
    if (writeExr(path.c_str(), temp.c_str(), image.width, image.height, image.isFloat ? 1 : 0,
                 image.pixels.data(), error, sizeof error) != 0)
      throw Error("cannot write " + path.string() + ": " + error, Error::Kind::Runtime);
  });
}

}  // namespace locshade::io
