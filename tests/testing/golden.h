#pragma once
// Golden-image comparison, shared by the render and replay suites, with the
// measures locshade-replay compare uses (compare/measures.h) over the whole
// image. A frame fails when more than kFailFraction of its pixels differ by
// more than kPixelFail (0.02, ~5 of 255 levels: above lavapipe's rounding
// noise at toon band edges, far below a band flip), or more than
// kHardFraction by more than kPixelHardFail. A missing golden fails. The
// driver the goldens were made with is recorded in tests/golden/DRIVER; a
// different driver fails with the command that regenerates them. On failure
// the actual image and a diff image (golden | actual | difference, as
// compare writes them) are written to the temp folder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "compare/heatmap.h"
#include "compare/measures.h"
#include "io/image.h"
#include "io/png_read.h"
#include "testing/assets.h"

namespace locshade::testing {

inline constexpr float kPixelFail = 0.02f;
inline constexpr double kFailFraction = 0.005;
inline constexpr float kPixelHardFail = 0.5f;
inline constexpr double kHardFraction = 0.0005;
inline constexpr const char* kRegenerate =
    "LOCSHADE_REGENERATE_GOLDENS=1 ctest --test-dir build -R 'Golden|Sample'";

// A difference of more than `threshold` (of 1) as levels of 255: a pixel
// whose largest channel difference exceeds the returned level fails.
inline int levelsOf(float threshold) {
  return int(std::floor(threshold * 255.0f));
}

inline void compareGolden(const std::string& name, const io::ImageView& image,
                          const std::string& driver) {
  const auto goldenDir = sourceDir() / "tests" / "golden";
  const auto golden = goldenDir / (name + ".png");
  const auto driverFile = goldenDir / "DRIVER";
  if (std::getenv("LOCSHADE_REGENERATE_GOLDENS")) {
    std::filesystem::create_directories(goldenDir);
    io::writeImage(golden, image);
    std::ofstream(driverFile) << driver << "\n";
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(golden))
      << "missing golden " << golden << "; make it with " << kRegenerate;
  std::string recorded;
  std::getline(std::ifstream(driverFile), recorded);
  ASSERT_EQ(recorded, driver) << "goldens were made with '" << recorded << "' but this is '"
                              << driver << "': regenerate with " << kRegenerate;
  const io::Rgba8Image expected = io::readPng(golden);
  ASSERT_EQ(expected.width, image.width) << golden;
  ASSERT_EQ(expected.height, image.height) << golden;
  compare::Background everyPixel;
  everyPixel.none = true;
  const compare::PixelMeasures m = compare::measurePixels(expected.view(), image, everyPixel);
  const int fail = levelsOf(kPixelFail), hard = levelsOf(kPixelHardFail);
  const double failFraction = m.shareBeyond(fail), hardFraction = m.shareBeyond(hard);
  if (failFraction > kFailFraction || hardFraction > kHardFraction) {
    const auto tmp = std::filesystem::temp_directory_path();
    const auto actualPath = tmp / ("locshade-actual-" + name + ".png");
    const auto diffPath = tmp / ("locshade-diff-" + name + ".png");
    io::writeImage(actualPath, image);
    const io::Rgba8Image heat = compare::differenceHeat(expected.view(), image, fail);
    const std::vector<io::ImageView> row{expected.view(), image, heat.view()};
    const std::vector<std::span<const io::ImageView>> rows{row};
    io::writeImage(diffPath, compare::tile(rows).view());
    ADD_FAILURE() << name << ": " << m.beyond(fail) << " pixels (" << 100.0 * failFraction
                  << "%) differ by more than " << fail << "/255 (limit " << 100.0 * kFailFraction
                  << "%), " << m.beyond(hard) << " (" << 100.0 * hardFraction << "%) by more than "
                  << hard << "/255 (limit " << 100.0 * kHardFraction << "%), max "
                  << m.maxDifference << "/255; actual " << actualPath << ", diff " << diffPath;
  }
}

}  // namespace locshade::testing
