#include "bake_options.h"

#include <array>

#include "common.h"
#include "error.h"

namespace locshade::cli {
namespace {

// One entry per kind of bake: its name for --bake and what it writes.
struct BakeKind {
  std::string_view name;
  std::string_view help;
};
constexpr std::array<BakeKind, 2> kBakeKinds{{
    {"mtoon",
     "with --export: VRM 1.0 MToon (VRMC_materials_mtoon), light 0's diffuse offsets as each "
     "material's shadingShiftTexture (docs/mtoon.md)"},
    {"face-map",
     "a face threshold map (SDF face shadow map) of --face for lilToon- and Genshin-style face "
     "shaders: OUT/face-map.png (16-bit), face-map.json (the convention), face-map-flags.png "
     "(what a map cannot hold); with --export also in the .glb (docs/face-map.md)"},
}};

std::string kindsHelp() {
  std::string text = "bake the edits of --bake-frame for another shader.";
  for (const BakeKind& kind : kBakeKinds)
    text += " " + std::string(kind.name) + ": " + std::string(kind.help) + ".";
  return text;
}

}  // namespace

void addBakeOptions(CLI::App& app, BakeArguments& a) {
  CLI::Option* bakeOption = app.add_option("--bake", a.bake, kindsHelp());
  app.add_option("--bake-frame", a.mtoon.frame,
                 "the frame whose blended offsets (and pose) are baked")
      ->default_val(0)
      ->needs(bakeOption);
  app.add_option("--bake-size", a.mtoon.texture.size, "texture size in texels per side (1..8192)")
      ->default_val(1024)
      ->needs(bakeOption);
  app.add_option("--bake-dilation", a.mtoon.texture.dilation,
                 "texels the texture grows past each UV island's edge (seams, filtering)")
      ->default_val(4)
      ->needs(bakeOption);
  app.add_option("--bake-encoding", a.encoding,
                 "mtoon: srgb (the default: three-vrm 3.5, the most used web player, decodes the "
                 "texture as sRGB) or linear (the MToon specification's, which UniVRM reads)")
      ->default_str("srgb")
      ->needs(bakeOption);
  app.add_option("--face", a.face,
                 "face-map: the face's mesh or node (a node: every mesh in its subtree); default: "
                 "the scene's only mesh")
      ->needs(bakeOption);
  app.add_option("--face-frame", a.faceFrame,
                 "face-map: a node (the head bone) whose +Z is the head's forward and +Y its up; "
                 "default: up from the plane of light 0's light keys (or its orbit over the "
                 "shot), forward from the face's mean normal")
      ->needs(bakeOption);
  app.add_option("--face-bits", a.faceBits, "face-map: 16 (default) or 8 bits per texel")
      ->default_val(16)
      ->needs(bakeOption);
  app.add_option("--face-sides", a.faceSides,
                 "face-map: auto (one map read mirrored when the face's UVs allow it, else a "
                 "right and a left map), mirrored (one map) or two")
      ->default_str("auto")
      ->needs(bakeOption);
}

BakeRequest bakeFrom(const BakeArguments& a) {
  BakeRequest request;
  if (a.bake.empty()) return request;
  const std::string kind = chooseFrom("--bake", a.bake, {kBakeKinds[0].name, kBakeKinds[1].name});
  if (kind == "mtoon") {
    if (!a.face.empty() || !a.faceFrame.empty())
      throw Error(std::string("--") + (a.face.empty() ? "face-frame" : "face") +
                  ": only with --bake face-map");
    bake::MToonOptions mtoon = a.mtoon;
    mtoon.encoding = chooseFrom("--bake-encoding", a.encoding, {"srgb", "linear"}) == "linear"
                         ? bake::TextureEncoding::Linear
                         : bake::TextureEncoding::Srgb;
    request.mtoon = mtoon;
    return request;
  }
  bake::FaceMapOptions face;
  face.frame = a.mtoon.frame;
  face.texture = a.mtoon.texture;
  face.face = a.face;
  face.headNode = a.faceFrame;
  face.bits = a.faceBits;
  const std::string sides = chooseFrom("--face-sides", a.faceSides, {"auto", "mirrored", "two"});
  face.sides = sides == "two"        ? bake::FaceSides::Two
               : sides == "mirrored" ? bake::FaceSides::Mirrored
                                     : bake::FaceSides::Auto;
  request.faceMap = face;
  return request;
}

}  // namespace locshade::cli
