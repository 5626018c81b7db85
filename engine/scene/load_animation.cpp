#include "scene/load_animation.h"

#include <algorithm>

#include "scene/load_accessor.h"

namespace locshade::scene::detail {

namespace {

// A sampler plus what its channels must agree with.
struct DecodedSampler {
  Sampler sampler;
  int outputType = 0;           // TINYGLTF_TYPE_*
  int outputComponentType = 0;  // TINYGLTF_COMPONENT_TYPE_*
};

Sampler::Interpolation interpolation(const LoadContext& ctx, const std::string& name,
                                     const std::string& where) {
  if (name == "LINEAR") return Sampler::Interpolation::Linear;
  if (name == "STEP") return Sampler::Interpolation::Step;
  if (name == "CUBICSPLINE") return Sampler::Interpolation::CubicSpline;
  ctx.fail(where + ".interpolation", quote(name) + " is not LINEAR, STEP or CUBICSPLINE");
}

std::vector<float> readTimes(const LoadContext& ctx, int accessor, const std::string& where) {
  const auto input = readAccessor(ctx, accessor, where, TINYGLTF_TYPE_SCALAR, ComponentRule::Float);
  if (input.count == 0) ctx.fail(where, "has no keyframes");
  std::vector<float> times(input.count);
  for (std::size_t i = 0; i < input.count; ++i) {
    times[i] = static_cast<float>(input.values[i]);
    if (i > 0 && !(times[i] > times[i - 1])) {
      ctx.fail(where, "time " + std::to_string(i) + " (" + number(times[i]) +
                          ") is not strictly increasing after " + number(times[i - 1]));
    }
  }
  return times;
}

DecodedSampler loadSampler(const LoadContext& ctx, const tinygltf::AnimationSampler& source,
                           const std::string& where) {
  DecodedSampler out;
  Sampler& s = out.sampler;
  s.interpolation = interpolation(ctx, source.interpolation, where);
  s.input = readTimes(ctx, source.input, where + ".input");
  const auto output = readAccessor(ctx, source.output, where + ".output", kAnyOutputType,
                                   ComponentRule::FloatOrNorm);
  const bool cubic = s.interpolation == Sampler::Interpolation::CubicSpline;
  if (cubic && s.input.size() < 2) ctx.fail(where + ".input", "CUBICSPLINE needs at least 2 keys");
  const std::size_t perKey = s.input.size() * (cubic ? 3 : 1);
  const bool scalar = output.components == 1;
  if (output.count == 0 || output.count % perKey != 0 || (!scalar && output.count != perKey)) {
    ctx.fail(where + ".output", "count " + std::to_string(output.count) + " does not match " +
                                    std::to_string(s.input.size()) + " keys" +
                                    (cubic ? " x 3 (CUBICSPLINE)" : ""));
  }
  s.components = output.components * static_cast<int>(output.count / perKey);
  s.values.resize(output.values.size());
  std::transform(output.values.begin(), output.values.end(), s.values.begin(),
                 [](double v) { return static_cast<float>(v); });
  out.outputType = output.components == 1   ? TINYGLTF_TYPE_SCALAR
                   : output.components == 3 ? TINYGLTF_TYPE_VEC3
                                            : TINYGLTF_TYPE_VEC4;
  out.outputComponentType = output.componentType;
  return out;
}

Channel::Path channelPath(const LoadContext& ctx, const std::string& path,
                          const std::string& where) {
  if (path == "translation") return Channel::Path::Translation;
  if (path == "rotation") return Channel::Path::Rotation;
  if (path == "scale") return Channel::Path::Scale;
  if (path == "weights") return Channel::Path::Weights;
  ctx.fail(where, quote(path) + " is not translation, rotation, scale or weights");
}

// The output type and component count a channel's path needs.
void checkOutput(const LoadContext& ctx, const Channel& channel, const DecodedSampler& sampler,
                 const std::vector<Node>& nodes, const std::vector<Mesh>& meshes,
                 const std::string& where) {
  int type = TINYGLTF_TYPE_VEC3;
  int components = 3;
  if (channel.path == Channel::Path::Rotation) {
    type = TINYGLTF_TYPE_VEC4;
    components = 4;
  } else if (channel.path == Channel::Path::Weights) {
    const int mesh = nodes[static_cast<std::size_t>(channel.node)].mesh;
    type = TINYGLTF_TYPE_SCALAR;
    components =
        mesh < 0 ? 0
                 : static_cast<int>(meshes[static_cast<std::size_t>(mesh)].defaultWeights.size());
    if (components == 0) ctx.fail(where, "animates weights of a node without morph targets");
  } else if (sampler.outputComponentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
    ctx.fail(where, "translation and scale outputs must be FLOAT");
  }
  if (sampler.outputType != type || sampler.sampler.components != components) {
    ctx.fail(where, "sampler " + std::to_string(channel.sampler) + " has " +
                        std::to_string(sampler.sampler.components) + " components per key, the " +
                        "target needs " + std::to_string(components));
  }
}

Animation loadAnimation(const LoadContext& ctx, std::size_t index, const std::vector<Node>& nodes,
                        const std::vector<Mesh>& meshes) {
  const auto& source = ctx.model.animations[index];
  const std::string where = item("animations", index);
  Animation animation;
  animation.name = source.name;
  std::vector<DecodedSampler> samplers;
  for (std::size_t s = 0; s < source.samplers.size(); ++s) {
    samplers.push_back(
        loadSampler(ctx, source.samplers[s], where + ".samplers[" + std::to_string(s) + "]"));
    animation.duration = std::max(animation.duration, samplers.back().sampler.input.back());
  }
  for (std::size_t c = 0; c < source.channels.size(); ++c) {
    const auto& ch = source.channels[c];
    const std::string field = where + ".channels[" + std::to_string(c) + "]";
    if (ch.target_node == -1) continue;  // no node: the channel animates nothing we know
    Channel channel;
    channel.sampler =
        static_cast<int>(ctx.ref(ch.sampler, samplers.size(), field + ".sampler", "samplers"));
    channel.node =
        static_cast<int>(ctx.ref(ch.target_node, nodes.size(), field + ".target.node", "nodes"));
    channel.path = channelPath(ctx, ch.target_path, field + ".target.path");
    checkOutput(ctx, channel, samplers[static_cast<std::size_t>(channel.sampler)], nodes, meshes,
                field);
    animation.channels.push_back(channel);
  }
  for (auto& s : samplers) animation.samplers.push_back(std::move(s.sampler));
  return animation;
}

}  // namespace

std::vector<Animation> loadAnimations(const LoadContext& ctx, const std::vector<Node>& nodes,
                                      const std::vector<Mesh>& meshes) {
  std::vector<Animation> animations;
  for (std::size_t i = 0; i < ctx.model.animations.size(); ++i) {
    animations.push_back(loadAnimation(ctx, i, nodes, meshes));
  }
  return animations;
}

}  // namespace locshade::scene::detail
