#pragma once
// Golden-image comparison with OpenImageIO, shared by the render and replay
// suites. A frame fails when more than kFailFraction of its pixels differ by
// more than kPixelFail (0.02, ~5 of 255 levels: above lavapipe's rounding
// noise at toon band edges, far below a band flip), or any pixel by more than
// kPixelHardFail over more than kHardFraction. A missing golden fails. The
// driver the goldens were made with is recorded in tests/golden/DRIVER; a
// different driver fails with the command that regenerates them. On failure
// the actual image and a diff image (x4) are written to the temp folder.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/image.h"
#include "testing/assets.h"

namespace locshade::testing {

inline constexpr float kPixelFail = 0.02f;
inline constexpr double kFailFraction = 0.005;
inline constexpr float kPixelHardFail = 0.5f;
inline constexpr double kHardFraction = 0.0005;
inline constexpr const char* kRegenerate =
    "LOCSHADE_REGENERATE_GOLDENS=1 ctest --test-dir build -R 'Golden|Sample'";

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
  const auto actualPath =
      std::filesystem::temp_directory_path() / ("locshade-actual-" + name + ".png");
  io::writeImage(actualPath, image);
  OIIO::ImageBuf expected(golden.string());
  OIIO::ImageBuf actual(actualPath.string());
  const auto result = OIIO::ImageBufAlgo::compare(actual, expected, kPixelFail, kPixelHardFail);
  const double pixels = double(image.width) * double(image.height);
  const double failFraction = double(result.nfail) / pixels;
  const auto hard = OIIO::ImageBufAlgo::compare(actual, expected, kPixelHardFail, kPixelHardFail);
  const double hardFraction = double(hard.nfail) / pixels;
  if (result.error || failFraction > kFailFraction || hardFraction > kHardFraction) {
    const auto diffPath =
        std::filesystem::temp_directory_path() / ("locshade-diff-" + name + ".png");
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(actual, expected);
    diff = OIIO::ImageBufAlgo::mul(diff, 4.0f);
    diff.write(diffPath.string());
    ADD_FAILURE() << name << ": " << result.nfail << " pixels (" << 100.0 * failFraction
                  << "%) differ by more than " << kPixelFail << ", max " << result.maxerror
                  << "; actual " << actualPath << ", diff " << diffPath;
  }
}

}  // namespace locshade::testing
