#pragma once
// Finite numbers in every document written: nlohmann writes NaN and Inf as
// null, so an export's light colour of +inf became [null, null, null] and an
// accessor's max null, silently. Every writer of an export, a report or a
// bake's metadata checks its document once here before it is written, in
// every build (a walk of the document: cheap beside the write).
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace locshade::io {

// Throws locshade::Error (Kind::Runtime: the engine made the value) naming
// `what` (the output, e.g. "--export out.glb"), the first non-finite
// number's path and its value, e.g. "--export out.glb:
// extras.locshade.lights[0].color[1] is +inf, not finite (nothing written)".
void requireFiniteJson(const nlohmann::json& document, std::string_view what);
void requireFiniteJson(const nlohmann::ordered_json& document, std::string_view what);

// The same for floats about to be written as binary data; `name` says what
// they are ("instance 0 keyframe 2 offsets"), `perItem` > 0 names the item and
// component of the first bad one.
void requireFiniteFloats(std::span<const float> values, std::string_view what,
                         std::string_view name, std::size_t perItem = 0);

// A value that may legitimately be infinite (a region error over an area of
// 0) as a document says it: the number, or null when it is not finite.
inline nlohmann::json numberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace locshade::io
