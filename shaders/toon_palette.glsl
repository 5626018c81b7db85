// The palette entry of a pixel (render/palette.h): per light, shade / lit /
// lit + highlight, as toon.frag's shade() decides them. Needs the Frame block
// (`frame`) and kLights declared before it is included.
#ifndef LOCSHADE_TOON_PALETTE_GLSL
#define LOCSHADE_TOON_PALETTE_GLSL
uint paletteIndex(vec4 diffuse, vec4 specular) {
  uint index = 0u;
  for (uint l = 0u; l < kLights; ++l) {
    uint lit = diffuse[l] >= frame.shading.x ? 1u : 0u;
    uint highlight = lit & (specular[l] >= frame.shading.y ? 1u : 0u);
    index |= (lit + highlight) << (2u * l);
  }
  return index;
}
#endif
