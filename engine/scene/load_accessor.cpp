#include "scene/load_accessor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "scene/load.h"

namespace locshade::scene::detail {

namespace {

int typeComponents(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

std::string typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    case kAnyOutputType:
      return "SCALAR, VEC3 or VEC4";
    default:
      return std::to_string(type);
  }
}

std::uint64_t componentBytes(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

bool typeAllowed(int type, int wanted) {
  if (wanted != kAnyOutputType) return type == wanted;
  return type == TINYGLTF_TYPE_SCALAR || type == TINYGLTF_TYPE_VEC3 || type == TINYGLTF_TYPE_VEC4;
}

bool componentAllowed(ComponentRule rule, int ct, bool normalized) {
  constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
  constexpr int kUByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
  constexpr int kUShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT) {
    return !normalized && rule != ComponentRule::Index && rule != ComponentRule::Joint;
  }
  switch (rule) {
    case ComponentRule::Float:
      return false;
    case ComponentRule::FloatOrUnorm:
      return normalized && (ct == kUByte || ct == kUShort);
    case ComponentRule::FloatOrNorm:
      return normalized && (ct == kByte || ct == kUByte || ct == kShort || ct == kUShort);
    case ComponentRule::Index:
      return !normalized &&
             (ct == kUByte || ct == kUShort || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    case ComponentRule::Joint:
      return !normalized && (ct == kUByte || ct == kUShort);
  }
  return false;
}

template <typename T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

// One component; normalized integers map as the glTF spec says.
double readComponent(const unsigned char* p, int ct, bool normalized) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const double v = load<std::int8_t>(p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const double v = load<std::uint8_t>(p);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const double v = load<std::int16_t>(p);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const double v = load<std::uint16_t>(p);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return load<std::uint32_t>(p);
    default:
      return static_cast<double>(load<float>(p));
  }
}

// A bufferView's bytes, checked against its buffer.
struct View {
  const unsigned char* data = nullptr;
  std::uint64_t length = 0;
  std::uint64_t stride = 0;  // 0: tightly packed
  std::size_t index = 0;
  std::uint64_t offset = 0;  // the view's byteOffset into its buffer
};

// The spec: an accessor's offset into its bufferView, and into the buffer
// (plus the view's byteOffset), are multiples of its component size, and so
// is a vertex stride (a misaligned FLOAT is read as garbage by GPUs).
void checkAlignment(const LoadContext& ctx, const std::string& where, std::uint64_t offset,
                    std::uint64_t stride, std::uint64_t componentSize, const View& view) {
  if (componentSize <= 1) return;
  if (offset % componentSize != 0 || (view.offset + offset) % componentSize != 0)
    ctx.fail(where, "byteOffset " + std::to_string(offset) + " (bufferView " +
                        std::to_string(view.index) + " at byte " + std::to_string(view.offset) +
                        ") is not a multiple of the component size " +
                        std::to_string(componentSize));
  if (stride % componentSize != 0)
    ctx.fail(where, "bufferView " + std::to_string(view.index) + " byteStride " +
                        std::to_string(stride) + " is not a multiple of the component size " +
                        std::to_string(componentSize));
}

View checkedView(const LoadContext& ctx, int index, const std::string& where) {
  const auto& model = ctx.model;
  View view;
  view.index = ctx.ref(index, model.bufferViews.size(), where + ".bufferView", "bufferViews");
  const auto& bv = model.bufferViews[view.index];
  const std::string name = item("bufferViews", view.index);
  const std::size_t b = ctx.ref(bv.buffer, model.buffers.size(), name + ".buffer", "buffers");
  const auto& data = model.buffers[b].data;
  if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset) {
    ctx.fail(name, "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " +
                       std::to_string(bv.byteLength) + " overruns buffers[" + std::to_string(b) +
                       "] (byteLength " + std::to_string(data.size()) + ")");
  }
  view.data = data.data() + bv.byteOffset;
  view.length = bv.byteLength;
  view.stride = bv.byteStride;
  view.offset = bv.byteOffset;
  return view;
}

// offset + stride * (count - 1) + elementSize <= view.length, without overflow.
void checkRange(const LoadContext& ctx, const std::string& where, std::uint64_t offset,
                std::uint64_t stride, std::uint64_t count, std::uint64_t elementSize,
                const View& view) {
  if (stride == 0 || elementSize == 0)  // callers refuse an unknown component type first
    ctx.fail(where, "an element of 0 bytes (stride " + std::to_string(stride) + ")");
  const bool fits = offset <= view.length &&
                    (count == 0 || (elementSize <= view.length - offset &&
                                    (count - 1) <= (view.length - offset - elementSize) / stride));
  if (!fits) {
    ctx.fail(where, "count " + std::to_string(count) + " at byteOffset " + std::to_string(offset) +
                        " (stride " + std::to_string(stride) + ") overruns bufferView " +
                        std::to_string(view.index) + " (byteLength " + std::to_string(view.length) +
                        ")");
  }
}

// Reads `count` elements of `components` components into out[first...].
void readElements(const unsigned char* base, std::uint64_t stride, std::size_t count,
                  int components, int ct, bool normalized, double* out) {
  const std::uint64_t bytes = componentBytes(ct);
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* element = base + i * stride;
    for (int c = 0; c < components; ++c) {
      *out++ = readComponent(element + static_cast<std::uint64_t>(c) * bytes, ct, normalized);
    }
  }
}

// Where a dense accessor's elements are, after checking that they fit.
struct DenseLayout {
  const unsigned char* first = nullptr;
  std::uint64_t stride = 0;
};

DenseLayout checkDense(const LoadContext& ctx, const tinygltf::Accessor& a,
                       const std::string& where, int components) {
  const View view = checkedView(ctx, a.bufferView, where);
  const std::uint64_t elementSize =
      componentBytes(a.componentType) * static_cast<std::uint64_t>(components);
  if (view.stride != 0 && view.stride < elementSize) {
    ctx.fail(where, "bufferView " + std::to_string(view.index) + " byteStride " +
                        std::to_string(view.stride) + " is smaller than the element size " +
                        std::to_string(elementSize));
  }
  const std::uint64_t stride = view.stride != 0 ? view.stride : elementSize;
  checkAlignment(ctx, where, a.byteOffset, stride, componentBytes(a.componentType), view);
  checkRange(ctx, where, a.byteOffset, stride, a.count, elementSize, view);
  return {view.data + a.byteOffset, stride};
}

std::vector<std::size_t> readSparseIndices(const LoadContext& ctx, const tinygltf::Accessor& a,
                                           const std::string& where, std::size_t sparseCount) {
  const auto& s = a.sparse.indices;
  const std::string field = where + ".sparse.indices";
  if (!componentAllowed(ComponentRule::Index, s.componentType, false)) {
    ctx.fail(field, "componentType " + std::to_string(s.componentType) +
                        " is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  }
  if (s.byteOffset < 0) ctx.fail(field, "byteOffset " + std::to_string(s.byteOffset) + " < 0");
  const View view = checkedView(ctx, s.bufferView, field);
  const std::uint64_t bytes = componentBytes(s.componentType);
  const auto offset = static_cast<std::uint64_t>(s.byteOffset);
  checkAlignment(ctx, field, offset, bytes, bytes, view);
  checkRange(ctx, field, offset, bytes, sparseCount, bytes, view);
  std::vector<std::size_t> indices(sparseCount);
  for (std::size_t i = 0; i < sparseCount; ++i) {
    const double v = readComponent(view.data + offset + i * bytes, s.componentType, false);
    indices[i] = static_cast<std::size_t>(v);
    if (indices[i] >= a.count || (i > 0 && indices[i] <= indices[i - 1])) {
      ctx.fail(field + "[" + std::to_string(i) + "]",
               std::to_string(indices[i]) + " is out of range (count " + std::to_string(a.count) +
                   ") or not above the previous index");
    }
  }
  return indices;
}

void applySparse(const LoadContext& ctx, const tinygltf::Accessor& a, const std::string& where,
                 AccessorValues& out) {
  if (a.sparse.count < 1 || static_cast<std::size_t>(a.sparse.count) > a.count) {
    ctx.fail(where + ".sparse.count",
             std::to_string(a.sparse.count) + " is not in 1.." + std::to_string(a.count));
  }
  const auto sparseCount = static_cast<std::size_t>(a.sparse.count);
  const auto indices = readSparseIndices(ctx, a, where, sparseCount);
  const auto& s = a.sparse.values;
  const std::string field = where + ".sparse.values";
  if (s.byteOffset < 0) ctx.fail(field, "byteOffset " + std::to_string(s.byteOffset) + " < 0");
  const View view = checkedView(ctx, s.bufferView, field);
  const auto components = static_cast<std::size_t>(out.components);
  const std::uint64_t elementSize = componentBytes(a.componentType) * components;
  const auto offset = static_cast<std::uint64_t>(s.byteOffset);
  checkAlignment(ctx, field, offset, elementSize, componentBytes(a.componentType), view);
  checkRange(ctx, field, offset, elementSize, sparseCount, elementSize, view);
  for (std::size_t i = 0; i < sparseCount; ++i) {
    readElements(view.data + offset + i * elementSize, elementSize, 1, out.components,
                 a.componentType, a.normalized, out.values.data() + indices[i] * components);
  }
}

void checkFormat(const LoadContext& ctx, const tinygltf::Accessor& a, const std::string& where,
                 int type, ComponentRule rule) {
  if (!typeAllowed(a.type, type)) {
    ctx.fail(where, "type " + typeName(a.type) + " where " + typeName(type) + " is required");
  }
  if (!componentAllowed(rule, a.componentType, a.normalized)) {
    ctx.fail(where, "componentType " + std::to_string(a.componentType) +
                        (a.normalized ? " (normalized)" : "") + " is not allowed here");
  }
}

}  // namespace

std::span<const unsigned char> bufferViewBytes(const LoadContext& ctx, int index,
                                               const std::string& where) {
  const View view = checkedView(ctx, index, where);
  return {view.data, static_cast<std::size_t>(view.length)};
}

void checkAccessorTotal(const LoadContext& ctx) {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < ctx.model.accessors.size(); ++i) {
    const auto& a = ctx.model.accessors[i];
    const auto components = static_cast<std::uint64_t>(typeComponents(a.type));
    // Views bound the others (readAccessor checks their ranges); an unknown
    // type fails when the accessor is read.
    if (a.bufferView != -1 || components == 0) continue;
    if (a.count > (kMaxTotalAccessorValues - total) / components) {
      ctx.fail(item("accessors", i), "count " + std::to_string(a.count) +
                                         ": the accessors without a bufferView declare over " +
                                         std::to_string(kMaxTotalAccessorValues) +
                                         " zero values in all");
    }
    total += a.count * components;
  }
}

std::uint64_t checkAccessorSize(const LoadContext& ctx, int index, const std::string& where) {
  const std::size_t i = ctx.ref(index, ctx.model.accessors.size(), where, "accessors");
  const auto& a = ctx.model.accessors[i];
  const std::string name = where + ": " + item("accessors", i);
  const auto components = static_cast<std::uint64_t>(typeComponents(a.type));
  if (components == 0) ctx.fail(name, "type " + typeName(a.type) + " is not an accessor type");
  // Before the element size is used: an unknown component type has none (a
  // stride of 0 would divide the range check by zero).
  if (componentBytes(a.componentType) == 0)
    ctx.fail(name, "componentType " + std::to_string(a.componentType) +
                       " is not a glTF component type (5120, 5121, 5122, 5123, 5125 or 5126)");
  if (a.bufferView < -1) ctx.fail(name + ".bufferView", std::to_string(a.bufferView) + " < 0");
  if (a.bufferView >= 0) checkDense(ctx, a, name, typeComponents(a.type));
  if (a.count > kMaxAccessorValues / components) {
    ctx.fail(name, "count " + std::to_string(a.count) + " exceeds the cap of " +
                       std::to_string(kMaxAccessorValues) + " values");
  }
  return a.count * components;
}

AccessorValues readAccessor(const LoadContext& ctx, int index, const std::string& where, int type,
                            ComponentRule rule) {
  const std::size_t i = ctx.ref(index, ctx.model.accessors.size(), where, "accessors");
  const auto& a = ctx.model.accessors[i];
  const std::string name = where + ": " + item("accessors", i);
  checkFormat(ctx, a, name, type, rule);
  AccessorValues out;
  out.count = a.count;
  out.components = typeComponents(a.type);
  out.componentType = a.componentType;
  const auto components = static_cast<std::uint64_t>(out.components);
  if (a.bufferView < -1) ctx.fail(name + ".bufferView", std::to_string(a.bufferView) + " < 0");
  // Ranges first: a huge count over a small view is reported as such.
  DenseLayout dense;
  if (a.bufferView >= 0) dense = checkDense(ctx, a, name, out.components);
  if (a.count > kMaxAccessorValues / components) {
    ctx.fail(name, "count " + std::to_string(a.count) + " exceeds the cap of " +
                       std::to_string(kMaxAccessorValues) + " values");
  }
  if (a.count * components > kMaxTotalAccessorValues - ctx.accessorValues) {
    ctx.fail(name, "count " + std::to_string(a.count) + ": the accessors would decode over " +
                       std::to_string(kMaxTotalAccessorValues) + " values in all");
  }
  ctx.accessorValues += a.count * components;
  out.values.assign(a.count * components, 0.0);
  if (dense.first != nullptr) {
    readElements(dense.first, dense.stride, out.count, out.components, a.componentType,
                 a.normalized, out.values.data());
  }
  if (a.sparse.isSparse) applySparse(ctx, a, name, out);
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) ctx.requireFinite(out.values, name);
  return out;
}

}  // namespace locshade::scene::detail
