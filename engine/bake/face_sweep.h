#pragma once
// The face-map bake's sweep (bake/face_map.h, docs/face-map.md): the table
// of directions towards the key light and light-key weights at every angle
// of the sweep, built on the CPU in fp64, and the GPU pass that sweeps every
// texel of the face's UV raster with it (shaders/face_sweep.comp, layout.h
// FaceSweepPush) and dilates the angles it finds (bake_dilate.comp). The
// fp64 twin is in tests/bake_face_map_test.cpp.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "bake/head_frame.h"
#include "gpu/context.h"

namespace locshade::bake {

// Angles of the main sweep per side (0..180 degrees, 1 degree apart), and of
// each elevation probe (4 degrees apart): the boundary is interpolated
// between two angles, so its error is second order in the step (under 0.01
// degree for these smooth terms); a state that changes and changes back
// within one step is not seen.
inline constexpr std::uint32_t kFaceSweepAngles = 181;
inline constexpr std::uint32_t kFaceProbeAngles = 46;
// How far above and below the sweep's elevation the probes sweep (a key
// light moved by about the height a lighting artist keys a face at), and by
// how much more than the unedited boundary the edit's boundary may move
// there before the texel is flagged as depending on the elevation.
inline constexpr double kElevationProbeDegrees = 20.0;
inline constexpr double kElevationToleranceDegrees = 5.0;
// The sweep's table (layout.h, FaceSweepPush): the six sets of rows of
// `channels` floats padded to a multiple of 4, directions towards the light from `head` and the
// light keys' weights (edit::lightKeyWeights, fp64, stored fp32) for keys
// travelling along `keyDirections` (unit).
std::vector<float> faceSweepRows(const HeadFrame& head, std::span<const glm::dvec3> keyDirections,
                                 std::uint32_t channels);

struct FaceSweepInput {
  std::uint32_t size = 0;        // texels per side
  std::uint32_t channels = 0;    // 4 + light keys
  std::vector<float> planar;     // [channel][texel]; uncoveredTexel() in channel 0 where uncovered
  std::vector<float> spread;     // the same layout: max - min of overlapping triangles
  std::vector<float> tolerance;  // per channel: the largest spread that is one surface
  std::vector<float> rows;       // faceSweepRows
  HeadFrame head;                // the rows' frame and elevation (the closed form's)
  double threshold = 0.5;        // d0
  std::uint32_t dilation = 0;    // passes over the angle maps
};
struct FaceSweep {
  std::vector<float> right, left;    // radians, uncoveredTexel() where nothing reached
  std::vector<std::uint32_t> flags;  // kFace* bits (before dilation)
};
// face_sweep.comp over every texel, then bake_dilate.comp over both angle
// maps (one submit).
FaceSweep sweepFace(gpu::Context& context, const FaceSweepInput& input);

}  // namespace locshade::bake
