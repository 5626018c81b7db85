// compare/: the measures, thresholds, heat map, folder pairing and reports
// of locshade-replay compare, on images and replay folders made here (no
// GPU): each measure against counts worked out by hand, every refusal, and
// the JUnit file against the Jenkins schema (tests/compare/junit-10.xsd).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "compare/compare.h"
#include "compare/heatmap.h"
#include "compare/measures.h"
#include "compare/reports.h"
#include "compare/shots.h"
#include "compare/thresholds.h"
#include "error.h"
#include "io/image.h"
#include "io/png_read.h"
#include "testing/assets.h"

namespace locshade {
namespace {

namespace fs = std::filesystem;
using compare::Background;
using io::Rgba8Image;
using nlohmann::json;

using Rgba = std::array<std::uint8_t, 4>;
constexpr Rgba kGrey{0x33, 0x33, 0x33, 0xff};  // the replay's default background

Rgba8Image solid(std::uint32_t w, std::uint32_t h, Rgba c) {
  Rgba8Image image{w, h, {}};
  image.pixels.resize(std::size_t{w} * h * 4);
  for (std::size_t i = 0; i < image.pixels.size(); i += 4)
    std::copy(c.begin(), c.end(), image.pixels.begin() + std::ptrdiff_t(i));
  return image;
}

void set(Rgba8Image& image, std::uint32_t x, std::uint32_t y, Rgba c) {
  std::copy(c.begin(), c.end(), image.pixels.begin() + std::ptrdiff_t((y * image.width + x) * 4));
}

Rgba at(const Rgba8Image& image, std::uint32_t x, std::uint32_t y) {
  Rgba c;
  std::copy_n(image.pixels.begin() + std::ptrdiff_t((y * image.width + x) * 4), 4, c.begin());
  return c;
}

// A toon-like frame: grey background, a w/2 x h/2 block of surface in the
// middle (lit white on its left half, shade on its right).
Rgba8Image toonFrame(std::uint32_t w, std::uint32_t h) {
  Rgba8Image image = solid(w, h, kGrey);
  for (std::uint32_t y = h / 4; y < h / 4 + h / 2; ++y)
    for (std::uint32_t x = w / 4; x < w / 4 + w / 2; ++x)
      set(image, x, y, x < w / 2 ? Rgba{255, 255, 255, 255} : Rgba{168, 168, 168, 255});
  return image;
}

// The same layout as --view classes draws it: light 0 lit (128) on the
// left, shade (0) on the right.
Rgba8Image classesFrame(std::uint32_t w, std::uint32_t h) {
  Rgba8Image image = solid(w, h, kGrey);
  for (std::uint32_t y = h / 4; y < h / 4 + h / 2; ++y)
    for (std::uint32_t x = w / 4; x < w / 4 + w / 2; ++x)
      set(image, x, y, x < w / 2 ? Rgba{128, 0, 0, 255} : Rgba{0, 0, 0, 255});
  return image;
}

struct FolderSpec {
  std::string log = "shot.json";
  std::string logSha = std::string(64, 'a');
  std::string sceneSha = std::string(64, 'b');
  std::string device = "llvmpipe (LLVM 15.0.6, 256 bits)";
  std::string view = "toon";
  std::string background = "#333333";
  std::string format = "png";
  std::uint32_t width = 64, height = 48;
};

// A replay output folder as locshade-replay writes one: report.json (the
// fields compare reads) and frame.NNNN.png files.
void writeFolder(const fs::path& dir, const std::map<int, Rgba8Image>& frames,
                 const FolderSpec& spec = {}) {
  fs::create_directories(dir);
  const json report = {{"report_format", 3},
                       {"device",
                        {{"name", spec.device},
                         {"driver", "llvmpipe"},
                         {"driver_info", "Mesa 22.3.6 (LLVM 15.0.6)"}}},
                       {"inputs",
                        {{"strokes", "strokes/" + spec.log},
                         {"strokes_sha256", spec.logSha},
                         {"scene", "assets/scene.glb"},
                         {"scene_sha256", spec.sceneSha}}},
                       {"identity",
                        {{"strokes_sha256", spec.logSha},
                         {"scene_sha256", spec.sceneSha},
                         {"width", spec.width},
                         {"height", spec.height},
                         {"view", spec.view},
                         {"format", spec.format},
                         {"background", spec.background},
                         {"up", "y"},
                         {"cpu_reference", false},
                         {"skip_noop_strokes", false}}},
                       {"totals", {{"total_ms", 1000.0}}}};
  std::ofstream(dir / "report.json") << report.dump(2);
  for (const auto& [frame, image] : frames) {
    char name[32];
    std::snprintf(name, sizeof name, "frame.%04d.png", frame);
    io::writeImage(dir / name, image.view());
  }
}

std::map<int, Rgba8Image> sameFrames(const std::vector<int>& numbers, const Rgba8Image& image) {
  std::map<int, Rgba8Image> frames;
  for (int f : numbers) frames.emplace(f, image);
  return frames;
}

std::string errorOf(const std::function<void()>& body) {
  try {
    body();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::InvalidInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no locshade::Error thrown";
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

// xmllint's verdict on `file` against the vendored Jenkins JUnit schema.
std::string validateJunit(const fs::path& file) {
  const fs::path log = file.parent_path() / "xmllint.log";
  const std::string command =
      "xmllint --noout --schema '" +
      (testing::sourceDir() / "tests" / "compare" / "junit-10.xsd").string() + "' '" +
      file.string() + "' >'" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return (status == 0 ? "valid: " : "INVALID: ") + testing::readFile(log);
}

// ---- reading PNG -------------------------------------------------------------

TEST(CompareTest, PngReadGivesBackWhatWriteImageWrote) {
  Rgba8Image image = solid(37, 11, {0, 0, 0, 0});
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = std::uint8_t((i * 2654435761u) >> 13);
  const fs::path path = testing::tempDir() / "frame.png";
  io::writeImage(path, image.view());
  const Rgba8Image back = io::readPng(path);
  EXPECT_EQ(back.width, 37u);
  EXPECT_EQ(back.height, 11u);
  EXPECT_EQ(back.pixels, image.pixels);
  const std::string bytes = testing::readFile(path);
  const io::PngSize size = io::pngSize(
      std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), "frame.png");
  EXPECT_EQ(size.width, 37u);
  EXPECT_EQ(size.height, 11u);
}

TEST(CompareTest, PngReadRefusesWhatIsNotAWholePng) {
  const fs::path dir = testing::tempDir();
  io::writeImage(dir / "whole.png", solid(64, 64, {1, 2, 3, 255}).view());
  std::string bytes = testing::readFile(dir / "whole.png");
  std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(dir / "text.png", std::ios::binary) << "{\"not\": \"a png\"}";
  EXPECT_CONTAINS(errorOf([&] { io::readPng(dir / "cut.png"); }), "cut.png: cannot decode PNG");
  EXPECT_CONTAINS(errorOf([&] { io::readPng(dir / "text.png"); }), "text.png: not a PNG file");
  try {
    io::readPng(dir / "absent.png");
    ADD_FAILURE() << "read a file that does not exist";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::Runtime);
    EXPECT_CONTAINS(e.what(), "absent.png");
  }
}

// ---- measures ----------------------------------------------------------------

TEST(CompareTest, IdenticalFramesMeasureNothing) {
  const Rgba8Image a = toonFrame(64, 48);
  const compare::PixelMeasures m =
      compare::measurePixels(a.view(), a.view(), compare::parseBackground("#333333"));
  EXPECT_EQ(m.pixels, 64u * 48u);
  EXPECT_EQ(m.covered, 32u * 24u);
  EXPECT_EQ(m.maxDifference, 0);
  EXPECT_EQ(m.beyond(0), 0u);
  EXPECT_EQ(m.psnr(), std::numeric_limits<double>::infinity());
}

TEST(CompareTest, PixelsCountByTheirLargestChannelDifference) {
  const Rgba8Image golden = toonFrame(64, 48);
  Rgba8Image run = golden;
  set(run, 20, 20, {254, 255, 255, 255});    // 1 level, covered
  set(run, 21, 20, {252, 255, 253, 255});    // 3 levels (largest channel), covered
  set(run, 40, 20, {158, 168, 168, 255});    // 10 levels, covered
  set(run, 0, 0, {0x33, 0x33, 0x3a, 0xff});  // background in the golden: covered in the run (7)
  const compare::PixelMeasures m =
      compare::measurePixels(golden.view(), run.view(), compare::parseBackground("#333333"));
  EXPECT_EQ(m.covered, 32u * 24u + 1u);
  EXPECT_EQ(m.histogram[1], 1u);
  EXPECT_EQ(m.histogram[3], 1u);
  EXPECT_EQ(m.histogram[7], 1u);
  EXPECT_EQ(m.histogram[10], 1u);
  EXPECT_EQ(m.histogram[0], 32u * 24u - 3u);
  EXPECT_EQ(m.maxDifference, 10);
  EXPECT_EQ(m.beyond(2), 3u);
  EXPECT_EQ(m.beyond(7), 1u);
  EXPECT_DOUBLE_EQ(m.shareBeyond(2), 3.0 / double(32 * 24 + 1));
  // Squared differences: 1 + (9 + 4) + 49 + 100 = 163 over 64*48*4 channels.
  const double mse = 163.0 / (64.0 * 48.0 * 4.0);
  EXPECT_NEAR(m.psnr(), 10.0 * std::log10(255.0 * 255.0 / mse), 1e-12);
}

TEST(CompareTest, TransparentBackgroundIsAlphaZero) {
  Rgba8Image golden = solid(8, 8, {0, 0, 0, 0});
  set(golden, 1, 1, {0, 0, 0, 255});  // a black surface pixel
  Rgba8Image run = golden;
  set(run, 2, 2, {9, 9, 9, 0});  // colour under alpha 0: still background
  const compare::PixelMeasures m =
      compare::measurePixels(golden.view(), run.view(), compare::parseBackground("transparent"));
  EXPECT_EQ(m.covered, 1u);
  EXPECT_EQ(m.beyond(0), 0u);
  EXPECT_EQ(m.maxDifference, 0);  // what alpha 0 hides is not a difference
  EXPECT_CONTAINS(errorOf([] { compare::parseBackground("#12345"); }), "'#12345'");
  EXPECT_TRUE(compare::parseBackground("#33333300").transparent);
  EXPECT_FALSE(compare::parseBackground("#33333380").transparent);
}

TEST(CompareTest, ClassChangesCountOncePerPixelByKind) {
  const Background grey = compare::parseBackground("#333333");
  Rgba8Image golden = solid(6, 1, kGrey), run = golden;
  set(golden, 0, 0, {0, 0, 0, 255});  // shade -> lit
  set(run, 0, 0, {128, 0, 0, 255});
  set(golden, 1, 0, {128, 128, 0, 255});  // light 1 lit -> shade, light 0 unchanged
  set(run, 1, 0, {128, 0, 0, 255});
  set(golden, 2, 0, {128, 0, 0, 255});  // lit -> highlight
  set(run, 2, 0, {255, 0, 0, 255});
  set(run, 3, 0, {0, 0, 0, 255});       // background -> surface: silhouette
  set(golden, 4, 0, {0, 128, 0, 255});  // light 0 gains, light 1 loses: the first rule wins
  set(run, 4, 0, {128, 0, 0, 255});
  set(golden, 5, 0, {128, 0, 0, 255});  // 128 -> 127: the same class (nearest level)
  set(run, 5, 0, {127, 0, 0, 255});
  const compare::ClassMeasures m = compare::measureClasses(golden.view(), run.view(), grey);
  EXPECT_EQ(m.covered, 6u);
  EXPECT_EQ(m.shadeToLit, 2u);
  EXPECT_EQ(m.litToShade, 1u);
  EXPECT_EQ(m.highlight, 1u);
  EXPECT_EQ(m.coverage, 1u);
  EXPECT_EQ(m.changed(), 5u);
  EXPECT_DOUBLE_EQ(m.share(), 5.0 / 6.0);
}

TEST(CompareTest, JudgePassesAtTheLimitAndFailsBeyondIt) {
  compare::PixelMeasures m;
  m.covered = 10000;
  m.histogram[0] = 9995;
  m.histogram[3] = 5;
  m.maxDifference = 3;
  compare::ClassMeasures c;
  c.covered = 10000;
  c.litToShade = 5;
  const compare::Thresholds t{2, 0.0005, 0.0005};
  EXPECT_TRUE(compare::judge(m, &c, t).pass);  // exactly 0.05 % each
  c.litToShade = 6;
  const compare::Verdict v = compare::judge(m, &c, t);
  EXPECT_FALSE(v.pass);
  ASSERT_EQ(v.reasons.size(), 1u);
  EXPECT_CONTAINS(v.reasons[0],
                  "0.06 % of covered pixels changed between lit, shade and highlight");
  m.histogram[3] = 6;
  EXPECT_EQ(compare::judge(m, nullptr, t).reasons.size(), 1u);  // no classes: pixels only
  EXPECT_CONTAINS(compare::judge(m, nullptr, t).reasons[0], "differ by more than 2/255");
}

// ---- the diff image ----------------------------------------------------------

TEST(CompareTest, HeatMapColoursEachPixelByItsDifference) {
  const Rgba8Image golden = toonFrame(64, 48);
  Rgba8Image run = golden;
  set(run, 20, 20, {254, 255, 255, 255});
  set(run, 21, 20, {245, 255, 255, 255});
  set(run, 22, 20, {100, 255, 255, 255});
  const Rgba8Image heat = compare::differenceHeat(golden.view(), run.view(), 2);
  const auto rgb = [](const std::array<std::uint8_t, 3>& c) { return Rgba{c[0], c[1], c[2], 255}; };
  EXPECT_EQ(at(heat, 20, 20), rgb(compare::heat::kWithinTolerance));
  EXPECT_EQ(at(heat, 22, 20), rgb(compare::heat::kBeyondHigh));
  const Rgba mid = at(heat, 21, 20);  // 10 levels: between yellow and red
  EXPECT_EQ(mid[0], 255);
  EXPECT_GT(mid[1], 0);
  EXPECT_LT(mid[1], compare::heat::kBeyondLow[1]);
  EXPECT_EQ(at(heat, 19, 20), (Rgba{63, 63, 63, 255}));  // white dimmed to a quarter
  EXPECT_EQ(at(heat, 0, 0), (Rgba{12, 12, 12, 255}));    // #333333 dimmed

  Rgba8Image runClasses = classesFrame(64, 48);
  set(runClasses, 20, 20, {0, 0, 0, 255});
  const Rgba8Image changes = compare::classChanges(classesFrame(64, 48).view(), runClasses.view(),
                                                   compare::parseBackground("#333333"));
  EXPECT_EQ(at(changes, 20, 20), rgb(compare::heat::kLitToShade));

  const std::vector<io::ImageView> row{golden.view(), run.view(), heat.view()};
  const std::vector<std::span<const io::ImageView>> rows{row, row};
  const Rgba8Image tiled = compare::tile(rows);
  EXPECT_EQ(tiled.width, 4 + 3 * (64 + 4u));
  EXPECT_EQ(tiled.height, 4 + 2 * (48 + 4u));
  EXPECT_EQ(at(tiled, 4 + 68 + 22, 4 + 20), (Rgba{100, 255, 255, 255}));  // the run panel

  const Background grey = compare::parseBackground("#333333");
  const std::vector<io::ImageView> both{golden.view(), run.view()};
  const compare::Box found = compare::coveredBox(both, grey);
  EXPECT_EQ(found.x, 16u);  // the 32x24 block at (16, 12)
  EXPECT_EQ(found.y, 12u);
  EXPECT_EQ(found.width, 32u);
  EXPECT_EQ(found.height, 24u);
  // The measures find the same box on their way.
  const compare::PixelMeasures measured = compare::measurePixels(golden.view(), run.view(), grey);
  EXPECT_EQ(measured.coveredBox.x, found.x);
  EXPECT_EQ(measured.coveredBox.y, found.y);
  EXPECT_EQ(measured.coveredBox.width, found.width);
  EXPECT_EQ(measured.coveredBox.height, found.height);
  const compare::Box box = compare::grow(found, 8, 64, 48);
  EXPECT_EQ(box.x, 8u);
  EXPECT_EQ(box.y, 4u);
  EXPECT_EQ(box.width, 48u);
  EXPECT_EQ(box.height, 40u);
  const compare::Box edge = compare::grow(found, 100, 64, 48);  // kept inside the image
  EXPECT_EQ(edge.x + edge.width, 64u);
  EXPECT_EQ(edge.y + edge.height, 48u);
  const Rgba8Image cropped = compare::crop(run.view(), box);
  EXPECT_EQ(at(cropped, 22 - 8, 20 - 4), (Rgba{100, 255, 255, 255}));
  const Rgba8Image empty = solid(10, 10, kGrey);
  const std::vector<io::ImageView> none{empty.view()};
  EXPECT_TRUE(compare::coveredBox(none, grey).empty());
  EXPECT_EQ(compare::grow(compare::coveredBox(none, grey), 8, 10, 10).width, 10u);  // all of it
}

// ---- pairing folders -----------------------------------------------------------

TEST(CompareTest, RefusesFoldersThatCannotBeCompared) {
  const fs::path dir = testing::tempDir();
  const Rgba8Image frame = toonFrame(64, 48);
  writeFolder(dir / "golden", sameFrames({0, 1, 2}, frame));
  writeFolder(dir / "missing", sameFrames({0, 2}, frame));
  writeFolder(dir / "foreign", sameFrames({0, 1, 2, 3}, frame));
  FolderSpec other;
  other.log = "other-shot.json";
  writeFolder(dir / "other", sameFrames({0, 1, 2}, frame), other);
  FolderSpec bigger;
  bigger.width = 128;
  writeFolder(dir / "bigger", sameFrames({0, 1, 2}, solid(128, 48, kGrey)), bigger);
  FolderSpec classes;
  classes.view = "classes";
  writeFolder(dir / "classes-view", sameFrames({0, 1, 2}, frame), classes);
  fs::create_directories(dir / "empty");
  const auto pair = [&](const char* run) { compare::pairShots(dir / "golden", dir / run, false); };
  EXPECT_CONTAINS(errorOf([&] { pair("missing"); }), "the run has no frame 1 of the goldens");
  EXPECT_CONTAINS(errorOf([&] { pair("foreign"); }), "the run has frame 3 that the goldens do not");
  EXPECT_CONTAINS(errorOf([&] { pair("other"); }),
                  "are of different shots: the goldens replay shot.json, the run other-shot.json");
  EXPECT_CONTAINS(errorOf([&] { pair("bigger"); }), "size 64x48 against 128x48");
  EXPECT_CONTAINS(errorOf([&] { pair("classes-view"); }), "view \"toon\" against \"classes\"");
  EXPECT_CONTAINS(errorOf([&] { pair("empty"); }), "the run has no such shot");
  EXPECT_CONTAINS(errorOf([&] { compare::pairShots(dir / "empty", dir / "golden", false); }),
                  "no report.json in it or below");
  EXPECT_CONTAINS(errorOf([&] { compare::pairShots(dir / "golden", dir / "golden", true); }),
                  "--classes: the goldens keep no --view classes frames");
  // A frame whose file is not the size its report says.
  writeFolder(dir / "lying", sameFrames({0, 1, 2}, frame));
  io::writeImage(dir / "lying" / "frame.0001.png", solid(32, 48, kGrey).view());
  compare::CompareOptions o;
  o.golden = dir / "golden";
  o.run = dir / "lying";
  o.out = dir / "out-lying";
  EXPECT_CONTAINS(errorOf([&] { compare::compareRuns(o); }),
                  "frame.0001.png: size mismatch: the image is 32x48, its report.json says 64x48");
  EXPECT_FALSE(fs::exists(o.out)) << "a refused comparison wrote its folder";
  // EXR goldens (half-float linear) are not read.
  FolderSpec exr;
  exr.format = "exr";
  writeFolder(dir / "exr-golden", sameFrames({0}, frame), exr);
  writeFolder(dir / "exr-run", sameFrames({0}, frame), exr);
  EXPECT_CONTAINS(errorOf([&] { compare::pairShots(dir / "exr-golden", dir / "exr-run", false); }),
                  "compare reads PNG frames; these are exr (make goldens with --format png)");
  // A broken report names the file and the field.
  writeFolder(dir / "broken", sameFrames({0}, frame));
  std::ofstream(dir / "broken" / "report.json") << R"({"device": {"name": 3}})";
  EXPECT_CONTAINS(errorOf([&] { compare::readFrameFolder(dir / "broken"); }),
                  "report.json: device.name: expected a string, got 3");
}

TEST(CompareTest, TreesPairByPathAndClassesAttachToTheirShot) {
  const fs::path dir = testing::tempDir();
  const Rgba8Image frame = toonFrame(64, 48);
  FolderSpec classes;
  classes.view = "classes";
  for (const char* root : {"golden", "run"}) {
    writeFolder(dir / root / "sh010", sameFrames({0, 12}, frame));
    writeFolder(dir / root / "sh010" / "classes", sameFrames({0, 12}, classesFrame(64, 48)),
                classes);
    writeFolder(dir / root / "sh020", sameFrames({5}, frame));
  }
  const std::vector<compare::Shot> shots = compare::pairShots(dir / "golden", dir / "run", false);
  ASSERT_EQ(shots.size(), 2u);
  EXPECT_EQ(shots[0].name, "sh010");
  EXPECT_TRUE(shots[0].goldenClasses.has_value());
  EXPECT_TRUE(shots[0].runClasses.has_value());
  EXPECT_EQ(shots[1].name, "sh020");
  EXPECT_FALSE(shots[1].goldenClasses.has_value());
  // A run shot the goldens do not have is foreign; golden classes need the run's.
  writeFolder(dir / "run" / "sh030", sameFrames({0}, frame));
  EXPECT_CONTAINS(errorOf([&] { compare::pairShots(dir / "golden", dir / "run", false); }),
                  "sh030: a shot with no goldens");
  fs::remove_all(dir / "run" / "sh030");
  fs::remove_all(dir / "run" / "sh010" / "classes");
  EXPECT_CONTAINS(errorOf([&] { compare::pairShots(dir / "golden", dir / "run", false); }),
                  "the goldens keep --view classes frames, the run has none");
}

// ---- whole comparisons ---------------------------------------------------------

struct Folders {
  fs::path dir;
  compare::CompareOptions options;
};

// Goldens of 4 frames with classes; the run a copy the test then changes.
Folders goldensAndRun(std::uint32_t w = 64, std::uint32_t h = 48) {
  Folders s;
  s.dir = testing::tempDir();
  FolderSpec toon, classes;
  toon.width = classes.width = w;
  toon.height = classes.height = h;
  classes.view = "classes";
  for (const char* root : {"golden", "run"}) {
    writeFolder(s.dir / root, sameFrames({0, 1, 2, 3}, toonFrame(w, h)), toon);
    writeFolder(s.dir / root / "classes", sameFrames({0, 1, 2, 3}, classesFrame(w, h)), classes);
  }
  s.options.golden = s.dir / "golden";
  s.options.run = s.dir / "run";
  s.options.out = s.dir / "out";
  return s;
}

json summaryOf(const compare::CompareResult& r) {
  return json::parse(testing::readFile(r.summary));
}

TEST(CompareTest, TheSameRunTwicePasses) {
  Folders s = goldensAndRun();
  const compare::CompareResult r = compare::compareRuns(s.options);
  EXPECT_EQ(r.frames(), 4u);
  EXPECT_EQ(r.failed(), 0u);
  ASSERT_EQ(r.shots.size(), 1u);
  EXPECT_TRUE(r.shots[0].classes);
  EXPECT_FALSE(r.shots[0].driverDiffers);
  for (const compare::FrameResult& f : r.shots[0].frames) {
    EXPECT_TRUE(f.identical);
    EXPECT_TRUE(f.classesIdentical);
    EXPECT_TRUE(f.diffImage.empty());
  }
  EXPECT_EQ(r.outputs,
            (std::vector<fs::path>{s.options.out / "junit.xml", s.options.out / "summary.json"}));
  const json summary = summaryOf(r);
  EXPECT_TRUE(summary["passed"].get<bool>());
  EXPECT_EQ(summary["shots"][0]["results"].size(), 4u);
  EXPECT_CONTAINS(validateJunit(r.junit), "valid: ");
}

// What a driver's last-bit noise does to a toon frame, as measured across
// llvmpipe's vector widths (thresholds.h): many covered pixels one level
// off (texture rounding), a scattered two flipped at band edges (a term at
// the threshold; 2 of 57,600 covered pixels, under the 0.005 % limit).
TEST(CompareTest, DriverNoiseWithinTolerancePasses) {
  Folders s = goldensAndRun(640, 360);
  Rgba8Image noisy = toonFrame(640, 360), noisyClasses = classesFrame(640, 360);
  std::uint32_t k = 0;
  for (std::uint32_t y = 90; y < 270; ++y)
    for (std::uint32_t x = 160; x < 480; ++x, ++k) {
      Rgba c = at(noisy, x, y);
      if (k % 3 == 0) c[k % 2] = std::uint8_t(c[k % 2] - 1);  // a third of the surface, 1 level
      set(noisy, x, y, c);
    }
  for (std::uint32_t y : {100u, 200u}) {  // two pixels at the band edge go to shade
    set(noisy, 319, y, {168, 168, 168, 255});
    set(noisyClasses, 319, y, {0, 0, 0, 255});
  }
  FolderSpec toon, classes;
  toon.width = classes.width = 640;
  toon.height = classes.height = 360;
  classes.view = "classes";
  writeFolder(s.dir / "run", sameFrames({0, 1, 2, 3}, noisy), toon);
  writeFolder(s.dir / "run" / "classes", sameFrames({0, 1, 2, 3}, noisyClasses), classes);
  const compare::CompareResult r = compare::compareRuns(s.options);
  EXPECT_EQ(r.failed(), 0u);
  for (const compare::FrameResult& f : r.shots[0].frames) {
    EXPECT_FALSE(f.identical);
    EXPECT_EQ(f.pixels.maxDifference, 87);
    EXPECT_EQ(f.pixels.beyond(1), 2u);
    EXPECT_EQ(f.classes->litToShade, 2u);
  }
  // A third flipped pixel is beyond 0.005 % of 57,600 (2.88 pixels).
  set(noisy, 319, 150, {168, 168, 168, 255});
  writeFolder(s.dir / "run", sameFrames({0, 1, 2, 3}, noisy), toon);
  EXPECT_EQ(compare::compareRuns(s.options).failed(), 4u);
}

TEST(CompareTest, ARealChangeFailsWithItsFramesNamedAndADiffImage) {
  Folders s = goldensAndRun();
  // Frames 2 and 3: a 6x6 patch of the lit side turned to shade (3 % of
  // the covered pixels), in the toon image and its classes.
  std::map<int, Rgba8Image> toon = sameFrames({0, 1}, toonFrame(64, 48));
  std::map<int, Rgba8Image> classes = sameFrames({0, 1}, classesFrame(64, 48));
  Rgba8Image changed = toonFrame(64, 48), changedClasses = classesFrame(64, 48);
  for (std::uint32_t y = 20; y < 26; ++y)
    for (std::uint32_t x = 20; x < 26; ++x) {
      set(changed, x, y, {168, 168, 168, 255});
      set(changedClasses, x, y, {0, 0, 0, 255});
    }
  toon.emplace(2, changed);
  toon.emplace(3, changed);
  classes.emplace(2, changedClasses);
  classes.emplace(3, changedClasses);
  FolderSpec classesSpec;
  classesSpec.view = "classes";
  writeFolder(s.dir / "run", toon);
  writeFolder(s.dir / "run" / "classes", classes, classesSpec);
  const compare::CompareResult r = compare::compareRuns(s.options);
  ASSERT_EQ(r.failed(), 2u);
  const auto& frames = r.shots[0].frames;
  EXPECT_TRUE(frames[0].verdict.pass);
  EXPECT_TRUE(frames[1].verdict.pass);
  for (int i : {2, 3}) {
    const compare::FrameResult& f = frames[std::size_t(i)];
    EXPECT_EQ(f.frame, i);
    EXPECT_FALSE(f.verdict.pass);
    EXPECT_EQ(f.classes->litToShade, 36u);
    EXPECT_EQ(f.pixels.beyond(2), 36u);
    EXPECT_EQ(f.pixels.maxDifference, 87);
    ASSERT_FALSE(f.diffImage.empty());
    const Rgba8Image diff = io::readPng(f.diffImage);
    // golden | run | difference | class changes, each the covered 32x24
    // block and 8 pixels around it.
    EXPECT_EQ(diff.width, 4 + 4 * (48 + 4u));
    EXPECT_EQ(diff.height, 4 + 40 + 4u);
    // The class-change panel: the patch went from lit to shade.
    const std::uint32_t panel = 4 + 3 * 52;
    EXPECT_EQ(at(diff, panel + 22 - 8, 4 + 22 - 4),
              (Rgba{compare::heat::kLitToShade[0], compare::heat::kLitToShade[1],
                    compare::heat::kLitToShade[2], 255}));
  }
  EXPECT_EQ(frames[2].diffImage, s.options.out / "diff.0002.png");
  const json summary = summaryOf(r);
  EXPECT_FALSE(summary["passed"].get<bool>());
  EXPECT_EQ(summary["diff_images"], json({"diff.0002.png", "diff.0003.png"}));
  EXPECT_EQ(summary["shots"][0]["results"][2]["classes"]["lit_to_shade"], 36);
  const std::string junit = testing::readFile(r.junit);
  EXPECT_CONTAINS(junit, "failures=\"2\"");
  EXPECT_CONTAINS(junit, "name=\"frame 0002\"");
  EXPECT_CONTAINS(junit, "[[ATTACHMENT|" + fs::absolute(s.options.out / "diff.0002.png").string());
  EXPECT_CONTAINS(validateJunit(r.junit), "valid: ");

  // Relative attachments (GitLab), and a rerun that passes removes the
  // earlier diff images.
  s.options.attachmentBase = s.dir;
  compare::compareRuns(s.options);
  EXPECT_CONTAINS(testing::readFile(r.junit), "[[ATTACHMENT|out/diff.0002.png]]");
  writeFolder(s.dir / "run", sameFrames({0, 1, 2, 3}, toonFrame(64, 48)));
  writeFolder(s.dir / "run" / "classes", sameFrames({0, 1, 2, 3}, classesFrame(64, 48)),
              classesSpec);
  // A killed compare's staging folder (its process gone) goes too.
  fs::create_directories(s.options.out / ".tmp-compare-999999999");
  const compare::CompareResult again = compare::compareRuns(s.options);
  EXPECT_EQ(again.failed(), 0u);
  EXPECT_EQ(again.removedStale, 2u);
  EXPECT_FALSE(fs::exists(s.options.out / "diff.0002.png"));
  EXPECT_FALSE(fs::exists(s.options.out / ".tmp-compare-999999999"));
  for (const auto& entry : fs::directory_iterator(s.options.out))
    EXPECT_FALSE(entry.path().filename().string().starts_with(".tmp-")) << entry.path();
}

TEST(CompareTest, AnotherDriverGetsTheCrossDriverThresholdsOrIsRefusedWhenStrict) {
  Folders s = goldensAndRun();
  FolderSpec otherDriver;
  otherDriver.device = "llvmpipe (LLVM 15.0.6, 128 bits)";
  writeFolder(s.dir / "run", sameFrames({0, 1, 2, 3}, toonFrame(64, 48)), otherDriver);
  const compare::CompareResult r = compare::compareRuns(s.options);
  ASSERT_TRUE(r.shots[0].driverDiffers);
  EXPECT_EQ(r.shots[0].thresholds.tolerance, compare::kCrossDriver.tolerance);
  EXPECT_CONTAINS(r.shots[0].notes.at(0), "the cross-driver thresholds apply");
  s.options.strict = true;
  s.options.out = s.dir / "strict-out";
  EXPECT_CONTAINS(errorOf([&] { compare::compareRuns(s.options); }), "refused under --strict");
  EXPECT_FALSE(fs::exists(s.options.out));
}

TEST(CompareTest, AChangedLogIsSaidAndStillCompared) {
  Folders s = goldensAndRun();
  FolderSpec edited;
  edited.logSha = std::string(64, 'c');
  writeFolder(s.dir / "run", sameFrames({0, 1, 2, 3}, toonFrame(64, 48)), edited);
  const compare::CompareResult r = compare::compareRuns(s.options);
  EXPECT_TRUE(r.shots[0].strokesChanged);
  EXPECT_FALSE(r.shots[0].sceneChanged);
  EXPECT_EQ(r.failed(), 0u);
  EXPECT_CONTAINS(r.shots[0].notes.at(0), "the stroke log changed since the goldens");
}

TEST(CompareTest, RefusesOutputInsideTheGoldensAndBadThresholds) {
  Folders s = goldensAndRun();
  s.options.out = s.dir / "golden" / "reports";
  EXPECT_CONTAINS(errorOf([&] { compare::compareRuns(s.options); }), "is inside the goldens");
  s.options.out = s.dir / "out";
  s.options.tolerance = 300;
  EXPECT_CONTAINS(errorOf([&] { compare::compareRuns(s.options); }), "--tolerance");
  s.options.tolerance.reset();
  s.options.maxClassShare = 1.5;
  EXPECT_CONTAINS(errorOf([&] { compare::compareRuns(s.options); }), "--max-class-changed");
}

TEST(CompareTest, XmlEscapeKeepsTheFileWellFormed) {
  EXPECT_EQ(compare::xmlEscape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
  EXPECT_EQ(compare::xmlEscape(std::string("x\x01y\tz", 5)), "x?y\tz");
  EXPECT_EQ(compare::xmlEscape("caf\xc3\xa9"), "caf\xc3\xa9");  // UTF-8 kept
  EXPECT_EQ(compare::xmlEscape("caf\xe9!"), "caf?!");           // Latin-1 byte replaced
  EXPECT_EQ(compare::xmlEscape("\xed\xa0\x80"), "???");         // a surrogate
}

}  // namespace
}  // namespace locshade
