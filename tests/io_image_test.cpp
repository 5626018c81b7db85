// Frame images (io/image.h): PNG through libpng, EXR through the
// OpenImageIO module loaded on first use; both read back with OpenImageIO.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "error.h"
#include "io/image.h"
#include "testing/assets.h"

namespace locshade::io {
namespace {

namespace fs = std::filesystem;

// 5 x 3 RGBA8 with every channel different, alpha included.
std::vector<std::uint8_t> pattern() {
  std::vector<std::uint8_t> p(5 * 3 * 4);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<std::uint8_t>((i * 37 + 11) % 256);
  return p;
}

// Read back as stored: PNG's alpha is straight (unassociated), which
// OpenImageIO would otherwise premultiply into the colour.
std::vector<float> readFloats(const fs::path& path, int& width, int& height) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  width = in->spec().width;
  height = in->spec().height;
  std::vector<float> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  EXPECT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data()));
  return pixels;
}

TEST(IoImage, PngKeepsEveryByteAndSaysSrgb) {
  const fs::path path = testing::tempDir() / "frame.png";
  const auto pixels = pattern();
  writeImage(path, {5, 3, false, pixels});
  int w = 0, h = 0;
  const std::vector<float> back = readFloats(path, w, h);
  ASSERT_EQ(w, 5);
  ASSERT_EQ(h, 3);
  for (std::size_t i = 0; i < pixels.size(); ++i)
    EXPECT_EQ(std::lround(back[i] * 255.0f), pixels[i]) << "byte " << i;
  const std::string bytes = testing::readFile(path);
  EXPECT_NE(bytes.find("sRGB"), std::string::npos);
  EXPECT_NE(bytes.find("IEND"), std::string::npos);
}

// RGBA8 sRGB in: linear half out (IEC 61966-2-1), alpha / 255.
TEST(IoImage, ExrFromRgba8IsLinear) {
  const fs::path path = testing::tempDir() / "frame.exr";
  const auto pixels = pattern();
  writeImage(path, {5, 3, false, pixels});
  int w = 0, h = 0;
  const std::vector<float> back = readFloats(path, w, h);
  ASSERT_EQ(w, 5);
  ASSERT_EQ(back.size(), pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const double c = pixels[i] / 255.0;
    const double want = i % 4 == 3     ? c
                        : c <= 0.04045 ? c / 12.92
                                       : std::pow((c + 0.055) / 1.055, 2.4);
    // half keeps 11 significant bits: relative error <= 2^-11.
    EXPECT_NEAR(back[i], want, want * 4.9e-4 + 1e-7) << "channel " << i;
  }
}

TEST(IoImage, ExrFromHalfKeepsTheValues) {
  const fs::path path = testing::tempDir() / "float.exr";
  // half 1.0 = 0x3C00, 0.5 = 0x3800, 2.0 = 0x4000, 0 = 0
  const std::vector<std::uint16_t> halves{0x3C00, 0x3800, 0x4000, 0x0000,
                                          0x3800, 0x3C00, 0x0000, 0x3C00};
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(halves.data()),
                                            halves.size() * 2);
  writeImage(path, {2, 1, true, bytes});
  int w = 0, h = 0;
  const std::vector<float> back = readFloats(path, w, h);
  const std::vector<float> want{1.0f, 0.5f, 2.0f, 0.0f, 0.5f, 1.0f, 0.0f, 1.0f};
  EXPECT_EQ(back, want);
}

TEST(IoImage, RefusalsNameThePath) {
  const auto pixels = pattern();
  const std::vector<std::uint8_t> halves(5 * 3 * 8);
  try {
    writeImage(testing::tempDir() / "float.png", {5, 3, true, halves});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("float.png: float frames can only be written as .exr"),
              std::string::npos);
  }
  const fs::path missing = testing::tempDir() / "no-such-folder" / "frame.png";
  try {
    writeImage(missing, {5, 3, false, pixels});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::Runtime);
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing));
}

}  // namespace
}  // namespace locshade::io
