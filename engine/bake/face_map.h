#pragma once
// The face-map bake (docs/face-map.md): a face threshold map ("SDF face
// shadow" map) of one face, baked from the log's edit at one frame, for the
// face shaders toon pipelines use (lilToon's Shadow SDF, Genshin-style
// community shaders). For each texel of the face's TEXCOORD_0 it holds the
// key light's angle round the head at which the texel stops being lit,
//
//   lit where L.N + o >= d0, o = keyframe blend + expression deltas at the
//   frame + the light keys' blend at the light's direction (all three layers),
//
// as the light sweeps from the head's front (0) to its back (180 degrees) on
// the head's right and on its left, stored as v = (1 - cos(angle)) / 2 so
// that a shader shades lit where v >= (1 - dot(F, L_h)) / 2 (F the head's
// forward, L_h the direction towards the light projected on the head's
// horizontal plane), and reads u mirrored (1 - u) for light from the left,
// or a second map when the face's UVs are not mirror-symmetric.
//
// On the GPU: the face's world normals at the frame (face_normals.comp),
// each channel of the sweep (normal x, y, z, the offset without light keys,
// each light key's offset) drawn in UV space by the UV raster
// (bake/uv_bake.h), the sweep per texel and the dilation of the angles
// (bake/face_sweep.h). The CPU builds the sweep's table of
// directions and light-key weights (fp64, edit::lightKeyWeights), checks
// mirror symmetry, quantises and encodes the PNGs. The fp64 twin is in
// tests/face_map_test.cpp.
//
// What a map cannot hold is counted, drawn (the flags image) and located:
// texels whose state changes more than once over the sweep or that turn lit
// as the light goes round (no threshold gives them), texels where
// overlapping UVs carry different normals or offsets (one texel, two
// surfaces), and texels whose edit moves the boundary by a different angle
// when the light is kElevationProbe higher or lower (a map keyed to the
// horizontal angle alone cannot follow it).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "bake/face_sweep.h"
#include "bake/head_frame.h"
#include "bake/uv_bake.h"
#include "gpu/context.h"
#include "session/session.h"

namespace locshade::bake {

// Two maps are needed when more than this share of the covered texels
// disagree with the mirrored lookup by more than kMirrorToleranceDegrees.
inline constexpr double kMirrorToleranceDegrees = 1.0;
inline constexpr double kMirrorMismatchShare = 0.005;

enum class FaceSides {
  Auto,      // one map read mirrored when the face allows it, else right and left maps
  Mirrored,  // one map, read mirrored for light from the left, whatever the face
  Two,       // right and left maps
};

struct FaceMapOptions {
  int frame = 0;            // --bake-frame: the frame whose edit and pose are baked
  std::string face;         // --face: a mesh's name, or a node's (its subtree); "" = the only mesh
  std::string headNode;     // --face-frame: a node whose +Z is forward and +Y up; "" = derived
  UvBakeOptions texture;    // --bake-size, --bake-dilation
  std::uint32_t bits = 16;  // --face-bits: 16 or 8 per texel
  FaceSides sides = FaceSides::Auto;
};

// A part of the face where the map is wrong: how many texels, and the box
// of their texel centres in UV space.
struct FaceRegion {
  std::uint64_t texels = 0;
  glm::dvec2 uvMin{0.0}, uvMax{0.0};
  void add(glm::dvec2 uv);
};

struct FaceMap {
  int frame = 0;
  std::uint32_t size = 0, bits = 16;
  int light = 0;           // the key light (light 0)
  double threshold = 0.5;  // d0
  HeadFrame head;
  std::vector<std::size_t> instances;       // the face's instances
  std::vector<scene::Instance> primitives;  // the same: node, mesh and primitive each
  std::string face;                         // what --face named (or the mesh chosen)
  std::size_t lightKeys = 0;                // the key light's light keys the sweep blends
  bool mirrored = true;                     // one map, read mirrored for light from the left
  // Angles in radians per texel (size x size, row 0 at v = 0), after
  // dilation; uncoveredTexel() where nothing reached.
  std::vector<float> right, left;
  std::vector<std::uint32_t> flags;  // kFace* bits per texel (before dilation)
  // The maps (leftPng empty when mirrored); the flags for people (colours)
  // and for tools (an 8-bit grey PNG whose value is the texel's kFace* bits).
  std::vector<unsigned char> rightPng, leftPng, flagsPng, maskPng;
  std::uint64_t covered = 0;
  FaceRegion flipsTwice, turnsLit, overlap, elevation;
  // Covered texels whose left angle differs from the right one at the mirrored
  // texel by more than kMirrorToleranceDegrees (or whose mirror is uncovered).
  FaceRegion asymmetric;
  std::vector<std::string> notes;
  double ms = 0.0;  // CPU wall of the whole bake
  // Its parts (CPU walls around each, waits included): the normals pass and
  // the UV raster of every channel; the sweep and dilation submit; the mirror
  // check, quantisation and PNG encoding.
  double rasterMs = 0.0, sweepMs = 0.0, encodeMs = 0.0;
};

// Bakes the face map of `options.face` at `options.frame` from `session`'s
// offsets (all three layers). Throws locshade::Error (InvalidInput) naming
// the option or field: no such face, a face without TEXCOORD_0 or with UVs
// outside [0, 1], a key light that is not directional, more than
// kFaceMaxKeys light keys, a head frame that cannot be found.
FaceMap bakeFaceMap(gpu::Context& context, session::Session& session,
                    const FaceMapOptions& options);

// The stored value of a texel whose boundary is `angle` radians:
// (1 - cos(angle)) / 2 quantised to `bits` (16 or 8), round to nearest.
std::uint32_t encodeAngle(double angle, std::uint32_t bits);
// The angle a stored value stands for (radians).
double decodeAngle(std::uint32_t value, std::uint32_t bits);

}  // namespace locshade::bake
