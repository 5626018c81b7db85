#include "bake_options.h"

#include "common.h"

namespace locshade::cli {

void addBakeOptions(CLI::App& app, BakeArguments& a) {
  CLI::Option* bakeOption =
      app.add_option("--bake", a.bake,
                     "with --export: bake the edits of --bake-frame into the materials for another "
                     "shader. mtoon: VRM 1.0 MToon (VRMC_materials_mtoon), light 0's diffuse "
                     "offsets as each material's shadingShiftTexture (docs/mtoon.md)");
  app.add_option("--bake-frame", a.mtoon.frame, "the frame whose blended offsets are baked")
      ->default_val(0)
      ->needs(bakeOption);
  app.add_option("--bake-size", a.mtoon.texture.size,
                 "shading-shift texture size in texels per side (1..8192)")
      ->default_val(1024)
      ->needs(bakeOption);
  app.add_option("--bake-dilation", a.mtoon.texture.dilation,
                 "texels the texture grows past each UV island's edge (seams, filtering)")
      ->default_val(4)
      ->needs(bakeOption);
  app.add_option("--bake-encoding", a.encoding,
                 "linear (the MToon specification) or srgb (for readers that decode the "
                 "texture as sRGB, as three-vrm 3.5 does)")
      ->default_str("linear")
      ->needs(bakeOption);
}

std::optional<bake::MToonOptions> bakeFrom(const BakeArguments& a) {
  if (a.bake.empty()) return std::nullopt;
  chooseFrom("--bake", a.bake, {"mtoon"});
  bake::MToonOptions mtoon = a.mtoon;
  mtoon.encoding = chooseFrom("--bake-encoding", a.encoding, {"linear", "srgb"}) == "srgb"
                       ? bake::TextureEncoding::Srgb
                       : bake::TextureEncoding::Linear;
  return mtoon;
}

}  // namespace locshade::cli
