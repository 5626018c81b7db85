#pragma once
// Internal to scene::load: images (decoded here with stb_image, never by
// tinygltf), texture references and base colour texture sampling.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

#include "scene/load_context.h"

namespace locshade::scene::detail {

// tinygltf image loader that decodes nothing. For URI and data: images it
// keeps the encoded bytes in Image::image; bufferView images are left alone
// (tinygltf hands over an unchecked pointer) and read after bounds checks.
bool captureImageBytes(tinygltf::Image* image, int index, std::string* err, std::string* warn,
                       int width, int height, const unsigned char* bytes, int size, void* user);

// An image decoded to 8-bit sRGB RGBA, row 0 at v = 0.
struct DecodedImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgba;
};

// A material's base colour texture as the sampler says to read it.
struct BaseColorTexture {
  std::shared_ptr<const DecodedImage> image;
  bool nearest = false;  // magFilter NEAREST, else bilinear
  int wrapS = TINYGLTF_TEXTURE_WRAP_REPEAT;
  int wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
  int texCoord = 0;  // which TEXCOORD_n
};

// The checks of loadBaseColorTextures without decoding anything: returns
// the bytes the base colour images will take decoded (RGBA8, each once).
std::uint64_t checkImages(const LoadContext& ctx);

// Checks every texture, sampler and image reference of materials and
// textures, that every image's bytes are present (a failed external image is
// an error, not tinygltf's warning) and have a decodable header within
// kMaxImagePixels. Returns, per material, its decoded base colour texture
// (null image when it has none).
std::vector<BaseColorTexture> loadBaseColorTextures(const LoadContext& ctx);

// Linear RGBA of `texture` at `uv` (sRGB colour decoded, alpha as stored).
glm::vec4 sampleTexture(const BaseColorTexture& texture, glm::vec2 uv);

}  // namespace locshade::scene::detail
