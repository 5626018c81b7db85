// Finite by construction (io/finite_json.h, io/image.h): every number of a
// document about to be written (an export's JSON, a report) and every
// channel of a half-float frame is checked once before the write, in every
// build; NaN and Inf were written as null or stored as such.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

#include "error.h"
#include "io/finite_json.h"
#include "io/image.h"
#include "testing/assets.h"
#include "testing/errors.h"

namespace locshade::io {
namespace {

namespace fs = std::filesystem;

std::string messageOf(const std::function<void()>& f) {
  return testing::errorMessage(f, Error::Kind::Runtime);
}

TEST(IoFinite, NonFiniteNumbersInADocumentAreNamedByPath) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  nlohmann::json doc = {{"extras", {{"locshade", {{"lights", {{{"color", {1.0, kInf, 0.5}}}}}}}}},
                        {"accessors", {{{"max", {2.0}}}}}};
  EXPECT_EQ(messageOf([&] { requireFiniteJson(doc, "--export out.glb"); }),
            "--export out.glb: extras.locshade.lights[0].color[1] is +inf, not finite (nothing "
            "written)");
  doc["extras"]["locshade"]["lights"][0]["color"][1] = 1.0;
  doc["accessors"][0]["max"][0] = std::nan("");
  EXPECT_EQ(messageOf([&] { requireFiniteJson(doc, "report.json"); }),
            "report.json: accessors[0].max[0] is nan, not finite (nothing written)");
  doc["accessors"][0]["max"][0] = 2.0;
  EXPECT_EQ(messageOf([&] { requireFiniteJson(doc, "x"); }), "<no error>");
  nlohmann::ordered_json ordered = {{"a", -kInf}};
  EXPECT_EQ(messageOf([&] { requireFiniteJson(ordered, "x"); }),
            "x: a is -inf, not finite (nothing written)");
  // What a report writes for a legitimately infinite region error.
  EXPECT_TRUE(numberOrNull(kInf).is_null());
  EXPECT_EQ(numberOrNull(0.25), 0.25);
  const std::vector<float> offsets = {0.0f, 1.0f, std::numeric_limits<float>::infinity(), 0.0f};
  EXPECT_EQ(
      messageOf([&] { requireFiniteFloats(offsets, "--export e.glb", "instance 0 key 1", 2); }),
      "--export e.glb: instance 0 key 1: item 1 component 0 is +inf, not finite (nothing "
      "written)");
}

// A half-float frame with an Inf (a colour past 65504) is refused before
// the file is written, in Release too.
TEST(IoFinite, HalfFloatFramesAreCheckedBeforeTheWrite) {
  const fs::path path = testing::tempDir() / "frame.exr";
  std::vector<std::uint8_t> pixels(2 * 2 * 8, 0);
  const std::uint16_t inf = 0x7C00, one = 0x3C00;
  for (std::size_t i = 0; i < 16; ++i) std::memcpy(pixels.data() + 2 * i, &one, 2);
  std::memcpy(pixels.data() + 2 * (4 * 3 + 2), &inf, 2);  // pixel (1, 1), channel 2
  const ImageView image{2, 2, true, pixels};
  EXPECT_EQ(messageOf([&] { writeImage(path, image); }),
            path.string() +
                ": pixel (1, 1) channel 2 is +inf in half float, not finite (nothing "
                "written)");
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace locshade::io
