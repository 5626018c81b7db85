#pragma once
// The bake to VRM MToon (VRMC_materials_mtoon 1.0, docs/mtoon.md):
// the offsets of light 0's diffuse channel, blended at one frame, baked into
// a shading-shift texture per material, with the factors that put MToon's
// step where locshade's band is. MToon shades
//   shading = N.L + shadingShiftFactor + texture.r * scale
//   shading = linearstep(-1 + toony, 1 - toony, shading)
// and locshade's toon band is lit where L.N + o >= d0, so the texture holds
// o - d0 up to the factor: shift + r * scale = o - d0. The texture is
// non-negative, so the factor carries the most negative offset. The
// continuous tone, clamp(L.N + o, 0, 1), is the ramp of toony 0.5 centred at
// 0.5. This room builds the textures and numbers; replay/export.cpp writes
// them into the .glb.
#include <cstdint>
#include <string>
#include <vector>

#include "bake/uv_bake.h"
#include "gpu/context.h"
#include "scene/scene.h"
#include "session/session.h"
#include "session/shot.h"

namespace locshade::bake {

enum class TextureEncoding {
  Linear,  // the specification: "the components of the texture are stored in linear colorspace"
  Srgb,    // for readers that decode it as sRGB (three-vrm 3.5.5 does)
};

struct MToonOptions {
  int frame = 0;  // the frame whose blended offsets are baked
  UvBakeOptions texture;
  // sRGB by default: three-vrm (3.5.5, the web's VRM player) decodes the
  // texture as sRGB whatever the file says, and a linear file read that way
  // agreed with the engine on as little as 38 % of pixels; readers that
  // follow the specification (UniVRM's VRM 1.0 importer) want Linear, and
  // the bake's note says so (docs/mtoon.md).
  TextureEncoding encoding = TextureEncoding::Srgb;
};

// What one material of the scene gets.
struct MaterialShift {
  int material = -1;               // index into the glTF's materials; -1: primitives without one
  bool textured = false;           // some primitive of it is edited at the frame
  std::vector<unsigned char> png;  // 8-bit grey, size x size (textured only)
  double shift = 0.0;              // shadingShiftFactor
  double scale = 0.0;              // shadingShiftTexture.scale (textured only)
  double toony = 0.0;              // shadingToonyFactor
  double shadeLevel = 0.0;         // shadeColorFactor = base colour factor x this
  // The texture's resolution in N.L: one 8-bit step (linear encoding), and
  // the largest error quantisation makes, where the band edge may move.
  double step = 0.0, maxQuantisationError = 0.0;
  std::uint64_t covered = 0;   // texels the primitives cover
  float lo = 0.0f, hi = 0.0f;  // offset range over the covered texels
};

struct MToonBake {
  int frame = 0;
  std::uint32_t size = 0;
  TextureEncoding encoding = TextureEncoding::Linear;
  std::vector<MaterialShift> materials;  // every material a drawn primitive uses
  std::vector<std::string> notes;        // what MToon cannot carry
  double ms = 0.0;  // CPU wall of the whole bake: passes, waits, quantisation, PNG encoding
};

// Bakes every material of `scene` that a triangle primitive uses. Throws
// locshade::Error (Kind::InvalidInput) naming the mesh, primitive and
// material where the bake would be wrong: an edited material drawn by a
// primitive without TEXCOORD_0 or with UVs outside [0, 1], or overlapping
// UVs whose offsets differ by more than the texture can show.
// The offsets baked are the session's at options.frame, all three layers.
MToonBake bakeMToon(gpu::Context& context, session::Session& session, const MToonOptions& options);

// The 8-bit texel of an offset (the bake's quantisation, also the fp64
// reference of the tests): `base` the offset of texel 0, `step` of one level.
std::uint8_t quantise(double offset, double base, double step, TextureEncoding encoding);
// What a reader recovers from texel q: the offset it stands for.
double dequantise(std::uint8_t q, double base, double step, TextureEncoding encoding);

}  // namespace locshade::bake
