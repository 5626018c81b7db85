#include "scene/load_image.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>

#include <stb/stb_image.h>

#include "scene/load.h"
#include "scene/load_accessor.h"
#include "scene/srgb.h"

namespace locshade::scene::detail {

namespace {

struct StbFree {
  void operator()(stbi_uc* pixels) const { stbi_image_free(pixels); }
};

std::string stbReason() {
  const char* reason = stbi_failure_reason();
  return reason ? reason : "unknown error";
}

std::span<const unsigned char> encodedBytes(const LoadContext& ctx, std::size_t index) {
  const auto& image = ctx.model.images[index];
  const std::string name = item("images", index);
  if (image.bufferView != -1) return bufferViewBytes(ctx, image.bufferView, name);
  if (image.image.empty()) {
    std::string why;
    for (const auto& refusal : ctx.refusals) why += "; " + refusal;
    ctx.fail(name + ".uri", quote(image.uri) + " could not be read" + why);
  }
  return image.image;
}

std::uint32_t bigEndian(std::span<const unsigned char> b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | b[at + static_cast<std::size_t>(i)];
  return v;
}

// Width and height from a PNG's IHDR or a JPEG's start-of-frame marker, read
// here because stb_image refuses the header of an image too large for it to
// decode with "unknown image type" (a valid 30000x30000 PNG), which would
// hide that the pixel cap is what refuses it.
std::optional<std::pair<std::uint64_t, std::uint64_t>> headerSize(
    std::span<const unsigned char> b) {
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() >= 24 && std::equal(kPng, kPng + 8, b.begin()) && b[12] == 'I' && b[13] == 'H' &&
      b[14] == 'D' && b[15] == 'R')
    return std::pair{bigEndian(b, 16, 4), bigEndian(b, 20, 4)};
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return std::nullopt;
  for (std::size_t at = 2; at + 9 <= b.size();) {
    if (b[at] != 0xFF) return std::nullopt;
    const unsigned char marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) return std::pair{bigEndian(b, at + 7, 2), bigEndian(b, at + 5, 2)};
    at += 2 + bigEndian(b, at + 2, 2);
  }
  return std::nullopt;
}

// Checks the header (and size) of image `index` without decoding pixels;
// returns its pixel count.
std::uint64_t checkImageHeader(const LoadContext& ctx, std::size_t index) {
  const auto bytes = encodedBytes(ctx, index);
  const std::string name = item("images", index);
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) ctx.fail(name, "is over 2 GiB");
  const auto capped = [&](std::uint64_t width, std::uint64_t height) {
    if (width == 0 || height == 0 || width * height > kMaxImagePixels)
      ctx.fail(name, std::to_string(width) + "x" + std::to_string(height) +
                         " pixels exceed the cap of " + std::to_string(kMaxImagePixels));
  };
  int width = 0, height = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), static_cast<int>(bytes.size()), &width, &height,
                             &channels)) {
    const std::string reason = stbReason();
    if (const auto size = headerSize(bytes)) capped(size->first, size->second);
    ctx.fail(name, "cannot be decoded: " + reason);
  }
  capped(static_cast<std::uint64_t>(std::max(width, 0)),
         static_cast<std::uint64_t>(std::max(height, 0)));
  return static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
}

std::shared_ptr<const DecodedImage> decodeImage(const LoadContext& ctx, std::size_t index) {
  checkImageHeader(ctx, index);
  const auto bytes = encodedBytes(ctx, index);
  int width = 0, height = 0, channels = 0;
  std::unique_ptr<stbi_uc, StbFree> pixels(stbi_load_from_memory(
      bytes.data(), static_cast<int>(bytes.size()), &width, &height, &channels, 4));
  if (!pixels) ctx.fail(item("images", index), "cannot be decoded: " + stbReason());
  auto image = std::make_shared<DecodedImage>();
  image->width = width;
  image->height = height;
  const std::size_t size = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4;
  image->rgba.assign(pixels.get(), pixels.get() + size);
  return image;
}

void checkWrap(const LoadContext& ctx, int mode, const std::string& where) {
  if (mode != TINYGLTF_TEXTURE_WRAP_REPEAT && mode != TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE &&
      mode != TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) {
    ctx.fail(where, std::to_string(mode) + " is not a wrap mode");
  }
}

// Checks a texture's source and sampler references (-1: none).
void checkTexture(const LoadContext& ctx, std::size_t index) {
  const auto& texture = ctx.model.textures[index];
  const std::string name = item("textures", index);
  if (texture.source != -1) {
    ctx.ref(texture.source, ctx.model.images.size(), name + ".source", "images");
  }
  if (texture.sampler != -1) {
    const std::size_t s =
        ctx.ref(texture.sampler, ctx.model.samplers.size(), name + ".sampler", "samplers");
    const auto& sampler = ctx.model.samplers[s];
    checkWrap(ctx, sampler.wrapS, item("samplers", s) + ".wrapS");
    checkWrap(ctx, sampler.wrapT, item("samplers", s) + ".wrapT");
  }
}

void checkTextureInfo(const LoadContext& ctx, int index, int texCoord, const std::string& where) {
  if (index == -1) return;
  ctx.ref(index, ctx.model.textures.size(), where + ".index", "textures");
  if (texCoord < 0) ctx.fail(where + ".texCoord", std::to_string(texCoord) + " < 0");
}

void checkMaterialTextures(const LoadContext& ctx, std::size_t index) {
  const auto& m = ctx.model.materials[index];
  const std::string name = item("materials", index);
  const auto& pbr = m.pbrMetallicRoughness;
  checkTextureInfo(ctx, pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                   name + ".pbrMetallicRoughness.baseColorTexture");
  checkTextureInfo(ctx, pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                   name + ".pbrMetallicRoughness.metallicRoughnessTexture");
  checkTextureInfo(ctx, m.normalTexture.index, m.normalTexture.texCoord, name + ".normalTexture");
  checkTextureInfo(ctx, m.occlusionTexture.index, m.occlusionTexture.texCoord,
                   name + ".occlusionTexture");
  checkTextureInfo(ctx, m.emissiveTexture.index, m.emissiveTexture.texCoord,
                   name + ".emissiveTexture");
}

BaseColorTexture baseColorTexture(const LoadContext& ctx, std::size_t material,
                                  std::vector<std::shared_ptr<const DecodedImage>>& cache) {
  BaseColorTexture out;
  const auto& info = ctx.model.materials[material].pbrMetallicRoughness.baseColorTexture;
  if (info.index == -1) return out;
  const auto& texture = ctx.model.textures[static_cast<std::size_t>(info.index)];
  if (texture.source == -1) return out;  // e.g. only an extension's image: treated as absent
  const auto source = static_cast<std::size_t>(texture.source);
  if (!cache[source]) cache[source] = decodeImage(ctx, source);
  out.image = cache[source];
  out.texCoord = info.texCoord;
  if (texture.sampler != -1) {
    const auto& sampler = ctx.model.samplers[static_cast<std::size_t>(texture.sampler)];
    out.nearest = sampler.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    out.wrapS = sampler.wrapS;
    out.wrapT = sampler.wrapT;
  }
  return out;
}

// Texture coordinate folded into [0, 1] by the wrap mode (in double, so huge
// coordinates never overflow an int).
double wrapCoordinate(double t, int mode) {
  if (mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return std::clamp(t, 0.0, 1.0);
  if (mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) {
    const double period = t - 2.0 * std::floor(t / 2.0);
    return period > 1.0 ? 2.0 - period : period;
  }
  return t - std::floor(t);
}

// A texel index one step outside [0, n) mapped back by the wrap mode.
int wrapIndex(int i, int n, int mode) {
  if (i >= 0 && i < n) return i;
  if (mode == TINYGLTF_TEXTURE_WRAP_REPEAT) return i < 0 ? n - 1 : 0;
  return i < 0 ? 0 : n - 1;
}

const std::array<float, 256>& srgbToLinear() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double c = static_cast<double>(i) / 255.0;
      t[i] = static_cast<float>(scene::srgbToLinear(c));
    }
    return t;
  }();
  return table;
}

glm::vec4 texel(const DecodedImage& image, int x, int y) {
  const auto& lut = srgbToLinear();
  const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                          static_cast<std::size_t>(x)) *
                         4;
  return {lut[image.rgba[at]], lut[image.rgba[at + 1]], lut[image.rgba[at + 2]],
          static_cast<float>(image.rgba[at + 3]) / 255.0f};
}

}  // namespace

bool captureImageBytes(tinygltf::Image* image, int, std::string*, std::string*, int, int,
                       const unsigned char* bytes, int size, void*) {
  if (image->bufferView != -1) return true;
  if (bytes != nullptr && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

std::uint64_t checkImages(const LoadContext& ctx) {
  const auto& model = ctx.model;
  for (std::size_t i = 0; i < model.textures.size(); ++i) checkTexture(ctx, i);
  for (std::size_t i = 0; i < model.materials.size(); ++i) checkMaterialTextures(ctx, i);
  std::vector<std::uint64_t> pixels(model.images.size());
  for (std::size_t i = 0; i < model.images.size(); ++i) pixels[i] = checkImageHeader(ctx, i);
  // The images baseColorTexture will decode, each once.
  std::vector<bool> used(model.images.size(), false);
  for (const auto& m : model.materials) {
    const int t = m.pbrMetallicRoughness.baseColorTexture.index;
    if (t < 0) continue;
    const int source = model.textures[static_cast<std::size_t>(t)].source;
    if (source >= 0) used[static_cast<std::size_t>(source)] = true;
  }
  std::uint64_t bytes = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i)
    if (used[i]) bytes += 4 * pixels[i];
  return bytes;
}

std::vector<BaseColorTexture> loadBaseColorTextures(const LoadContext& ctx) {
  const auto& model = ctx.model;
  checkImages(ctx);
  std::vector<std::shared_ptr<const DecodedImage>> cache(model.images.size());
  std::vector<BaseColorTexture> out;
  out.reserve(model.materials.size());
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    out.push_back(baseColorTexture(ctx, i, cache));
  }
  return out;
}

glm::vec4 sampleTexture(const BaseColorTexture& texture, glm::vec2 uv) {
  const DecodedImage& image = *texture.image;
  const double u = wrapCoordinate(static_cast<double>(uv.x), texture.wrapS) * image.width;
  const double v = wrapCoordinate(static_cast<double>(uv.y), texture.wrapT) * image.height;
  if (texture.nearest) {
    const int x = std::min(static_cast<int>(u), image.width - 1);
    const int y = std::min(static_cast<int>(v), image.height - 1);
    return texel(image, x, y);
  }
  // Bilinear between texel centres, in linear space.
  const double fx = u - 0.5, fy = v - 0.5;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const auto tx = static_cast<float>(fx - x0), ty = static_cast<float>(fy - y0);
  const int xa = wrapIndex(x0, image.width, texture.wrapS);
  const int xb = wrapIndex(x0 + 1, image.width, texture.wrapS);
  const int ya = wrapIndex(y0, image.height, texture.wrapT);
  const int yb = wrapIndex(y0 + 1, image.height, texture.wrapT);
  const glm::vec4 top = glm::mix(texel(image, xa, ya), texel(image, xb, ya), tx);
  const glm::vec4 bottom = glm::mix(texel(image, xa, yb), texel(image, xb, yb), tx);
  return glm::mix(top, bottom, ty);
}

}  // namespace locshade::scene::detail
