// The face-map bake (bake/face_map.h, bake/head_frame.h, docs/face-map.md):
// the head's frame, the value encoding, the sweep pass against its fp64
// twin on chosen texels, the whole bake of the orbiting-light sample against
// an fp64 twin that rasterises, interpolates and sweeps every texel itself,
// and what locshade-replay writes (files, the export's images and
// extras.locshade.face_map, refusals).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <stb/stb_image.h>
#include <unistd.h>

#include "bake/face_map.h"
#include "bake/head_frame.h"
#include "edit/light_keys.h"
#include "edit/stroke_log.h"
#include "error.h"
#include "replay/replay.h"
#include "scene/load.h"
#include "scene/pose.h"
#include "session/session.h"
#include "shaders/layout.h"
#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade::bake {
namespace {

namespace fs = std::filesystem;
namespace layout = gpu::layout;
using nlohmann::json;
constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;

class FaceMapTest : public testing::GpuTest {};

fs::path freshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() /
                       ("locshade-face-map-" + std::to_string(::getpid())) / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// ---- the fp64 twin of face_sweep.comp ----

struct TwinSweep {
  double angle = 0.0;
  unsigned transitions = 0;
  bool litFirst = false;
  double margin = 1e300;  // the smallest |L.N + o - d0| over the angles (how near a state flip)
};

// sweep(): `count` angles 0..pi on `side` at `elevation`, the key blend at
// each from edit::lightKeyWeights in double; x = (N, o - d0, o_k...).
TwinSweep twinSampled(const HeadFrame& head, const std::vector<glm::dvec3>& keys,
                      const std::vector<double>& x, int side, double elevation, unsigned count) {
  TwinSweep s;
  int walk = 0, best = 0;
  unsigned boundary = 0;
  double before = 0.0, after = 0.0;
  bool capture = false, previous = false;
  const double step = kPi / (count - 1);
  for (unsigned r = 0; r < count; ++r) {
    const glm::dvec3 l = towardsLight(head, step * r, side, elevation);
    const std::vector<double> w = edit::lightKeyWeights(keys, -l);
    double f = l.x * x[0] + l.y * x[1] + l.z * x[2] + x[3];
    for (std::size_t k = 0; k < w.size(); ++k) f += w[k] * x[4 + k];
    s.margin = std::min(s.margin, std::abs(f));
    const bool lit = f >= 0.0;
    if (capture) {
      after = f;
      capture = false;
    }
    if (r == 0)
      s.litFirst = lit;
    else if (lit != previous)
      ++s.transitions;
    previous = lit;
    walk += lit ? -1 : 1;
    if (walk < best) {
      best = walk;
      boundary = r + 1;
      before = f;
      capture = true;
    }
  }
  if (boundary == 0)
    s.angle = 0.0;
  else if (boundary == count)
    s.angle = kPi;
  else
    s.angle = (boundary - 1.0 + before / (before - after)) * step;
  return s;
}

// closedForm(): L.N - d0 = r cos(t - phi) + c, its crossings in (0, pi).
TwinSweep twinClosed(const HeadFrame& head, glm::dvec3 n, double d0, int side, double elevation) {
  const double a = std::cos(elevation) * glm::dot(head.forward, n);
  const double b = side * std::cos(elevation) * glm::dot(head.right, n);
  const double c = std::sin(elevation) * glm::dot(head.up, n) - d0;
  const double r = std::hypot(a, b);
  TwinSweep s;
  s.litFirst = a + c >= 0.0;
  std::vector<double> crossings;
  if (r > 0.0 && std::abs(c) < r) {
    const double phi = std::atan2(b, a), d = std::acos(-c / r);
    for (int k = -1; k <= 1; ++k)
      for (const double t : {phi - d + 2 * kPi * k, phi + d + 2 * kPi * k})
        if (t > 0.0 && t < kPi && crossings.size() < 2) crossings.push_back(t);
    std::sort(crossings.begin(), crossings.end());
    s.margin = std::min(1.0 - std::abs(c / r), std::abs(c + r) + std::abs(c - r));
  }
  s.transitions = static_cast<unsigned>(crossings.size());
  if (crossings.empty())
    s.angle = s.litFirst ? kPi : 0.0;
  else if (crossings.size() == 1) {
    const double t = crossings[0];
    s.angle = s.litFirst ? t : (kPi - t <= t ? 0.0 : kPi);
  } else {
    const double t1 = crossings[0], t2 = crossings[1];
    s.angle = s.litFirst ? (kPi - t2 <= t2 - t1 ? t1 : kPi) : (t2 - t1 <= t1 ? 0.0 : t2);
  }
  return s;
}

struct TwinTexel {
  TwinSweep right, left;
  std::uint32_t flags = 0;
  double probeMargin = 1e300;  // how near the elevation test is to its tolerance (radians)
};

// main(): the texel's flags and angles; overlap is the caller's.
TwinTexel twinTexel(const HeadFrame& head, const std::vector<glm::dvec3>& keys,
                    const std::vector<double>& x, double d0) {
  TwinTexel t;
  t.flags = layout::kFaceCovered;
  const glm::dvec3 n{x[0], x[1], x[2]};
  bool edited = false;
  for (std::size_t c = 3; c < x.size(); ++c) edited = edited || x[c] != 0.0;
  std::vector<double> v = x;
  v[3] -= d0;
  const double above =
      std::clamp(head.elevation + kElevationProbeDegrees * kDegree, -89 * kDegree, 89 * kDegree);
  const double below =
      std::clamp(head.elevation - kElevationProbeDegrees * kDegree, -89 * kDegree, 89 * kDegree);
  const double tolerance = kElevationToleranceDegrees * kDegree;
  for (const int side : {1, -1}) {
    TwinSweep s = edited ? twinSampled(head, keys, v, side, head.elevation, kFaceSweepAngles)
                         : twinClosed(head, n, d0, side, head.elevation);
    const bool right = side == 1;
    if (s.transitions > 1)
      t.flags |= right ? layout::kFaceRightFlipsTwice : layout::kFaceLeftFlipsTwice;
    else if (!(s.transitions == 0 || s.litFirst))
      t.flags |= right ? layout::kFaceRightTurnsLit : layout::kFaceLeftTurnsLit;
    if (edited) {
      const double shift = s.angle - twinClosed(head, n, d0, side, head.elevation).angle;
      bool dependent = false;
      for (const double e : {above, below}) {
        if (dependent) break;
        const double moved = twinSampled(head, keys, v, side, e, kFaceProbeAngles).angle -
                             twinClosed(head, n, d0, side, e).angle;
        t.probeMargin = std::min(t.probeMargin, std::abs(std::abs(moved - shift) - tolerance));
        dependent = std::abs(moved - shift) > tolerance;
      }
      if (dependent) t.flags |= right ? layout::kFaceRightElevation : layout::kFaceLeftElevation;
    }
    (right ? t.right : t.left) = s;
  }
  return t;
}

// ---- the head's frame and the encoding ----

TEST(FaceHeadFrame, OrbitTipsGiveTheirAxisAndCollinearTipsNone) {
  // the orbit of strokes/lee-light-orbit.json: towards-light tips at y = 0.85 (unnormalised)
  std::vector<glm::dvec3> tips;
  for (int k = 0; k < 4; ++k) {
    const double a = k * kPi / 2;
    tips.push_back(glm::normalize(glm::dvec3(0.5 * std::sin(a), 0.85, 0.5 * std::cos(a))));
  }
  const auto up = planeNormal(tips, {0, 1, 0});
  ASSERT_TRUE(up.has_value());
  EXPECT_NEAR(up->y, 1.0, 1e-12);
  EXPECT_NEAR(up->x, 0.0, 1e-12);
  EXPECT_NEAR(up->z, 0.0, 1e-12);
  // the hint picks the sign
  EXPECT_NEAR(planeNormal(tips, {0, -1, 0})->y, -1.0, 1e-12);
  const std::vector<glm::dvec3> line{{1, 0, 0}, {-1, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(planeNormal(line, {0, 1, 0}).has_value());
  EXPECT_FALSE(planeNormal(std::vector<glm::dvec3>(tips.begin(), tips.begin() + 2), {0, 1, 0}));

  const auto head = orthonormalFrame({0.1, 0.3, 1.0}, *up);
  ASSERT_TRUE(head.has_value());
  EXPECT_NEAR(glm::dot(head->forward, head->up), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(head->forward), 1.0, 1e-15);
  // the head's right of a +Z-facing, +Y-up head is -X (glTF's front is +Z)
  const auto front = orthonormalFrame({0, 0, 1}, {0, 1, 0});
  EXPECT_NEAR(front->right.x, -1.0, 1e-15);
  EXPECT_NEAR(glm::length(towardsLight(*front, kPi / 2, 1, 0.0) - front->right), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(towardsLight(*front, kPi / 2, -1, 0.0) + front->right), 0.0, 1e-15);
  EXPECT_NEAR(elevationOf(*front, towardsLight(*front, 0.7, 1, 0.4)), 0.4, 1e-12);
  EXPECT_FALSE(orthonormalFrame({0, 1, 0.01}, {0, 1, 0}).has_value());
}

TEST(FaceEncoding, FrontBackAndEveryAngleWithinAQuantum) {
  EXPECT_EQ(encodeAngle(0.0, 16), 0u);
  EXPECT_EQ(encodeAngle(kPi, 16), 65535u);
  EXPECT_NEAR(encodeAngle(kPi / 2, 16), 32767.5, 0.5);  // half way, either neighbour
  EXPECT_EQ(encodeAngle(kPi, 8), 255u);
  for (double a = 0.0; a <= kPi; a += 0.01) {
    const std::uint32_t q = encodeAngle(a, 16);
    // half a level of (1 - cos) / 2 is 1 / 131070 of the value
    EXPECT_NEAR((1 - std::cos(decodeAngle(q, 16))) / 2, (1 - std::cos(a)) / 2, 0.5 / 65535 + 1e-12);
  }
}

// ---- the sweep pass against the twin ----

TEST_F(FaceMapTest, SweepMatchesTheFp64Twin) {
  constexpr std::uint32_t kSize = 24;
  constexpr std::uint32_t kKeys = 3;
  constexpr std::uint32_t kChannels = 4 + kKeys;
  const std::size_t texels = kSize * kSize;
  const auto head = orthonormalFrame({0.2, -0.1, 1.0}, {0.05, 1.0, 0.1});
  ASSERT_TRUE(head.has_value());
  HeadFrame h = *head;
  h.elevation = 0.35;
  // keys travelling from the front, the right side and the back
  const std::vector<glm::dvec3> keys{-towardsLight(h, 0.0, 1, 0.3),
                                     -towardsLight(h, kPi / 2, 1, 0.3),
                                     -towardsLight(h, kPi, 1, 0.3)};
  FaceSweepInput in;
  in.size = kSize;
  in.channels = kChannels;
  in.planar.assign(kChannels * texels, 0.0f);
  in.spread.assign(kChannels * texels, 0.0f);
  in.tolerance.assign(kChannels, 0.01f);
  in.threshold = 0.45;
  in.head = h;
  in.rows = faceSweepRows(h, keys, kChannels);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::vector<double>> x(texels);
  for (std::size_t t = 0; t < texels; ++t) {
    if (t % 11 == 5) {  // uncovered
      in.planar[t] = uncoveredTexel();
      continue;
    }
    glm::dvec3 n{unit(rng), unit(rng), unit(rng)};
    n = glm::normalize(n);
    x[t] = {n.x, n.y, n.z, 0.0, 0.0, 0.0, 0.0};
    if (t % 3 != 0) {  // edited: offsets that make flips twice and turns lit common
      x[t][3] = 0.3 * unit(rng);
      for (std::uint32_t k = 0; k < kKeys; ++k) x[t][4 + k] = 0.9 * unit(rng);
    }
    for (std::uint32_t c = 0; c < kChannels; ++c) {
      const float v = static_cast<float>(x[t][c]);
      in.planar[c * texels + t] = v;
      x[t][c] = v;  // the twin starts from the floats the pass reads
    }
    if (t % 7 == 2) in.spread[(t % kChannels) * texels + t] = 0.02f;  // overlapping surfaces
  }
  const FaceSweep gpu = sweepFace(context(), in);
  // fp32 rows and sums (about 1e-6 of L.N + o) move a crossing by that much
  // over the slope between two angles; texels whose state comes within 1e-4
  // of flipping at some angle (or the elevation test within 1e-3 rad of its
  // tolerance) may flip either way and are left out, and there must be few.
  constexpr double kAngleTolerance = 2e-4;
  std::size_t compared = 0, skipped = 0, flagged = 0;
  for (std::size_t t = 0; t < texels; ++t) {
    if (x[t].empty()) {
      EXPECT_TRUE(isUncovered(gpu.right[t])) << "texel " << t;
      EXPECT_EQ(gpu.flags[t], 0u) << "texel " << t;
      continue;
    }
    TwinTexel twin = twinTexel(h, keys, x[t], in.threshold);
    if (t % 7 == 2) twin.flags |= layout::kFaceOverlap;
    if (std::min(twin.right.margin, twin.left.margin) < 1e-4 || twin.probeMargin < 1e-3) {
      ++skipped;
      continue;
    }
    ++compared;
    flagged += twin.flags != layout::kFaceCovered ? 1 : 0;
    EXPECT_EQ(gpu.flags[t], twin.flags) << "texel " << t;
    EXPECT_NEAR(gpu.right[t], twin.right.angle, kAngleTolerance) << "texel " << t << " (right)";
    EXPECT_NEAR(gpu.left[t], twin.left.angle, kAngleTolerance) << "texel " << t << " (left)";
  }
  EXPECT_GT(compared, texels * 8 / 10);
  EXPECT_LT(skipped, texels / 10);
  EXPECT_GT(flagged, 50u);  // the flags were exercised, not only the plain case
}

TEST_F(FaceMapTest, DilationFillsAroundTheFaceAndKeepsItsTexels) {
  constexpr std::uint32_t kSize = 16;
  const std::size_t texels = kSize * kSize;
  FaceSweepInput in;
  in.size = kSize;
  in.channels = 4;
  in.planar.assign(4 * texels, 0.0f);
  in.spread.assign(4 * texels, 0.0f);
  in.tolerance.assign(4, 0.01f);
  in.head = *orthonormalFrame({0, 0, 1}, {0, 1, 0});
  in.rows = faceSweepRows(in.head, {}, 4);
  for (std::size_t t = 0; t < texels; ++t) {
    const bool inside = t % kSize >= 6 && t % kSize < 10 && t / kSize >= 6 && t / kSize < 10;
    if (!inside)
      in.planar[t] = uncoveredTexel();
    else
      in.planar[2 * texels + t] = 1.0f;  // facing forward
  }
  const FaceSweep raw = sweepFace(context(), in);
  in.dilation = 2;
  const FaceSweep grown = sweepFace(context(), in);
  std::size_t filled = 0;
  for (std::size_t t = 0; t < texels; ++t) {
    if (!isUncovered(raw.right[t])) {
      EXPECT_EQ(grown.right[t], raw.right[t]) << "texel " << t;
      // N = forward: lit until L.N = d0, at acos(0.5) = 60 degrees (lavapipe's
      // fp32 acos is within 1e-4 rad)
      EXPECT_NEAR(raw.right[t], kPi / 3, 1e-4) << "texel " << t;
    } else if (!isUncovered(grown.right[t])) {
      ++filled;
      EXPECT_NEAR(grown.right[t], raw.right[6 * kSize + 6], 1e-6) << "texel " << t;
    }
    EXPECT_EQ(grown.flags[t], raw.flags[t]) << "texel " << t;
  }
  EXPECT_EQ(filled, 8u * 8u - 4u * 4u);  // two rings around the 4 x 4 face
}

// ---- the whole bake against a twin that rasterises and interpolates ----

std::array<double, 3> barycentric(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const double d = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
  const double l0 = ((b.y - c.y) * (p.x - c.x) + (c.x - b.x) * (p.y - c.y)) / d;
  const double l1 = ((c.y - a.y) * (p.x - c.x) + (a.x - c.x) * (p.y - c.y)) / d;
  return {l0, l1, 1.0 - l0 - l1};
}

// terms.comp's normal: the cofactor of the instance matrix, sign kept, normalised.
glm::dvec3 worldNormal(const glm::dmat3& m, glm::dvec3 n) {
  const glm::dmat3 cof(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
  const double det = glm::dot(m[0], cof[0]);
  const glm::dvec3 w = (det < 0 ? -1.0 : 1.0) * (cof * n);
  return glm::length(w) > 0 ? glm::normalize(w) : glm::dvec3(0, 0, 1);
}

TEST_F(FaceMapTest, OrbitSampleMatchesTheFp64TwinTexelByTexel) {
  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  const edit::StrokeLog log =
      edit::loadStrokeLog(testing::sourceDir() / "strokes/lee-light-orbit.json");
  session::SessionSettings settings;
  settings.render.width = 320;
  settings.render.height = 180;
  session::Session session(context(), lee, log, settings);
  session.applyLog(log, "lee-light-orbit.json");
  FaceMapOptions options;
  options.texture.size = 96;
  options.texture.dilation = 0;
  const FaceMap map = bakeFaceMap(context(), session, options);
  ASSERT_EQ(map.instances.size(), 1u);
  EXPECT_EQ(map.lightKeys, 4u);
  EXPECT_EQ(map.head.upFrom, "the plane of light 0's 4 light keys");
  EXPECT_NEAR(map.head.up.y, 1.0, 1e-9);
  // the orbit's towards-light vectors rise 0.85 over 0.5: atan(0.85 / 0.5)
  EXPECT_NEAR(map.head.elevation, std::atan2(0.85, 0.5), 1e-6);
  EXPECT_GT(map.head.forward.z, 0.99);  // LeePerrySmith looks along +Z

  // the twin's inputs: every vertex's world normal and its offsets
  const std::size_t inst = map.instances[0];
  const scene::Primitive& prim = lee.primitive(lee.instances[inst]);
  const session::PosedFrame posed = session.frame(0);
  const glm::dmat3 model(glm::dmat4(scene::instanceMatrix(lee, posed.pose(), lee.instances[inst])));
  const session::OffsetStore& store = session.offsets();
  const std::size_t columns = store.columns().size();
  std::vector<std::vector<float>> keyOffsets;
  std::vector<glm::dvec3> keyDirections;
  for (std::size_t k = 0; k < store.lightKeys().size(); ++k) {
    keyOffsets.push_back(store.lightKeyOffsets(inst, k));
    keyDirections.push_back(glm::normalize(store.lightKeys()[k].direction));
  }
  const std::vector<render::OffsetBinding> base = session.offsetsWithoutLightKeysAt(posed);
  const auto vertexVector = [&](std::uint32_t v) {
    const glm::dvec3 n = worldNormal(model, glm::dvec3(prim.normals[v]));
    std::vector<double> x{n.x, n.y, n.z, base.empty() ? 0.0 : base[inst].slotValue(v, 0)};
    for (const auto& o : keyOffsets) x.push_back(o[v * columns]);  // column 0: light 0 diffuse
    return x;
  };
  const std::uint32_t size = map.size;
  std::size_t compared = 0, agreed = 0, skipped = 0, edited = 0;
  double worst = 0.0;
  for (std::uint32_t y = 0; y < size; ++y) {
    for (std::uint32_t xTexel = 0; xTexel < size; ++xTexel) {
      const glm::dvec2 p{(xTexel + 0.5) / size, (y + 0.5) / size};
      std::vector<double> x;
      int hits = 0;
      bool nearEdge = false;
      for (std::size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
        const std::uint32_t i0 = prim.indices[t], i1 = prim.indices[t + 1],
                            i2 = prim.indices[t + 2];
        const glm::dvec2 a(prim.uvs[i0]), b(prim.uvs[i1]), c(prim.uvs[i2]);
        if (p.x < std::min({a.x, b.x, c.x}) - 1e-3 || p.x > std::max({a.x, b.x, c.x}) + 1e-3 ||
            p.y < std::min({a.y, b.y, c.y}) - 1e-3 || p.y > std::max({a.y, b.y, c.y}) + 1e-3)
          continue;
        const auto l = barycentric(p, a, b, c);
        const double lowest = std::min({l[0], l[1], l[2]});
        if (!(std::isfinite(lowest))) continue;
        if (lowest > -0.02 && lowest < 0.02) nearEdge = true;  // raster rules decide there
        if (lowest < 0.0) continue;
        ++hits;
        const auto x0 = vertexVector(i0), x1 = vertexVector(i1), x2 = vertexVector(i2);
        x.assign(x0.size(), 0.0);
        for (std::size_t ch = 0; ch < x.size(); ++ch)
          x[ch] = l[0] * x0[ch] + l[1] * x1[ch] + l[2] * x2[ch];
      }
      const std::size_t i = std::size_t{y} * size + xTexel;
      if (hits != 1 || nearEdge) continue;
      TwinTexel twin = twinTexel(map.head, keyDirections, x, map.threshold);
      if (std::min(twin.right.margin, twin.left.margin) < 1e-4 || twin.probeMargin < 1e-3) {
        ++skipped;
        continue;
      }
      ++compared;
      if (std::any_of(x.begin() + 3, x.end(), [](double v) { return v != 0.0; })) ++edited;
      ASSERT_TRUE(map.flags[i] & layout::kFaceCovered) << "texel " << xTexel << ", " << y;
      const std::uint32_t mask =
          ~layout::kFaceOverlap;  // one triangle here: the twin has no overlap
      const bool same = (map.flags[i] & mask) == twin.flags &&
                        std::abs(map.right[i] - twin.right.angle) <= 1e-3 &&
                        std::abs(map.left[i] - twin.left.angle) <= 1e-3;
      agreed += same ? 1 : 0;
      worst = std::max({worst, std::abs(map.right[i] - twin.right.angle),
                        std::abs(map.left[i] - twin.left.angle)});
      if (!same && compared - agreed <= 5)
        ADD_FAILURE() << "texel " << xTexel << ", " << y << ": flags " << map.flags[i] << " twin "
                      << twin.flags << ", right " << map.right[i] << " twin " << twin.right.angle
                      << ", left " << map.left[i] << " twin " << twin.left.angle
                      << " (tolerance 1e-3 rad)";
    }
  }
  // fp32 normals, interpolation and sums against fp64: 1e-3 rad (0.06 degree).
  EXPECT_GT(compared, 2000u);
  EXPECT_GT(edited, 20u);  // the cheek patch's texels, swept with its four light keys
  EXPECT_EQ(agreed, compared) << "worst " << worst << " rad";
  EXPECT_LT(skipped, compared / 20);
}

// ---- locshade-replay --bake face-map ----

replay::ReplayOptions faceOptions(const fs::path& dir, std::uint32_t size) {
  replay::ReplayOptions o;
  o.strokes = testing::sourceDir() / "strokes/lee-light-orbit.json";
  o.scene = testing::asset("LeePerrySmith/LeePerrySmith.glb");
  o.outDir = dir / "run";
  o.width = 320;
  o.height = 180;
  o.writeFrames = false;
  o.exportPath = dir / "face.glb";
  o.validation = testing::validationFromEnvironment();
  FaceMapOptions face;
  face.texture.size = size;
  o.faceMap = face;
  return o;
}

std::vector<unsigned char> fileBytes(const fs::path& path) {
  const std::string s = testing::readFile(path);
  return {s.begin(), s.end()};
}

TEST_F(FaceMapTest, ReplayWritesTheMapsTheirConventionAndTheExportsImages) {
  const fs::path dir = freshDir();
  const replay::ReplayOptions options = faceOptions(dir, 64);
  const replay::ReplayResult result = replay::runReplay(options);
  ASSERT_TRUE(result.faceMap.has_value());
  const FaceMap& map = *result.faceMap;
  const fs::path run = options.outDir;
  const json meta = json::parse(testing::readFile(run / "face-map.json"));
  EXPECT_EQ(meta.at("value"), "(1 - cos(angle)) / 2");
  EXPECT_EQ(meta.at("bits"), 16);
  EXPECT_EQ(meta.at("mirrored"), map.mirrored);
  EXPECT_EQ(meta.at("covered_texels"), map.covered);
  EXPECT_EQ(meta.at("files").at("map"), "face-map.png");
  EXPECT_EQ(meta.at("unrepresentable").at("flips_more_than_once").at("texels"),
            map.flipsTwice.texels);
  // the 16-bit file holds the encoded angles, row 0 at v = 0
  const auto png = fileBytes(run / "face-map.png");
  int w = 0, h = 0, channels = 0;
  stbi_us* texels =
      stbi_load_16_from_memory(png.data(), static_cast<int>(png.size()), &w, &h, &channels, 1);
  ASSERT_NE(texels, nullptr);
  EXPECT_EQ(w, 64);
  EXPECT_EQ(channels, 1);
  std::size_t checked = 0;
  for (std::size_t t = 0; t < map.right.size(); ++t) {
    if (isUncovered(map.right[t])) continue;
    ASSERT_EQ(texels[t], encodeAngle(map.right[t], 16)) << "texel " << t;
    ++checked;
  }
  stbi_image_free(texels);
  EXPECT_GT(checked, 1000u);
  EXPECT_EQ(fs::exists(run / "face-map-left.png"), !map.mirrored);
  EXPECT_TRUE(fs::exists(run / "face-map-flags.png"));
  // the mask holds every texel's flag bits
  const auto maskPng = fileBytes(run / "face-map-mask.png");
  unsigned char* mask =
      stbi_load_from_memory(maskPng.data(), static_cast<int>(maskPng.size()), &w, &h, &channels, 1);
  ASSERT_NE(mask, nullptr);
  EXPECT_EQ(channels, 1);
  for (std::size_t t = 0; t < map.flags.size(); ++t)
    ASSERT_EQ(mask[t], map.flags[t]) << "texel " << t;
  stbi_image_free(mask);
  EXPECT_EQ(meta.at("mask_bits").at("right_flips_more_than_once"), layout::kFaceRightFlipsTwice);

  // the export carries the same PNG and the same convention
  const std::string glb = testing::readFile(*options.exportPath);
  std::uint32_t jsonLength = 0;
  std::memcpy(&jsonLength, glb.data() + 12, 4);
  const json gltf = json::parse(glb.begin() + 20, glb.begin() + 20 + jsonLength);
  const json& face = gltf.at("extras").at("locshade").at("face_map");
  EXPECT_EQ(face.at("forward"), meta.at("forward"));
  const json& image = gltf.at("images").at(face.at("images").at("map").get<std::size_t>());
  EXPECT_EQ(image.at("mimeType"), "image/png");
  const json& view = gltf.at("bufferViews").at(image.at("bufferView").get<std::size_t>());
  const std::size_t binAt = 20 + jsonLength + 8 + view.value("byteOffset", std::size_t{0});
  EXPECT_EQ(glb.substr(binAt, view.at("byteLength").get<std::size_t>()),
            std::string(png.begin(), png.end()));
  // the scene's extras carry it too (Blender and three.js read those)
  EXPECT_EQ(gltf.at("scenes").at(0).at("extras").at("locshade").at("face_map"), face);
}

TEST_F(FaceMapTest, RefusesWhatItCannotBakeAndWritesNothing) {
  const fs::path dir = freshDir();
  replay::ReplayOptions options = faceOptions(dir, 32);
  options.faceMap->face = "Nose";
  try {
    replay::runReplay(options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("--face: 'Nose' names no node or mesh"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("'LeePerrySmith'"), std::string::npos) << e.what();
  }
  options.faceMap->face.clear();
  options.faceMap->headNode = "Head";
  try {
    replay::runReplay(options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--face-frame: no node is named 'Head'"),
              std::string::npos)
        << e.what();
  }
  options.faceMap->headNode.clear();
  options.faceMap->bits = 12;
  EXPECT_THROW(replay::runReplay(options), Error);
  EXPECT_FALSE(fs::exists(*options.exportPath));
  EXPECT_FALSE(fs::exists(options.outDir / "face-map.png"));
}

}  // namespace
}  // namespace locshade::bake
