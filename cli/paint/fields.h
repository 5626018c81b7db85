#pragma once
// Reading a painter message's fields (docs/painter-protocol.md): each reader
// refuses a bad value with locshade::Error naming the field's path
// ("pick.uv[1]: must be finite"), so a refused message says what to fix.
#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "render/renderer.h"
#include "session/views.h"

namespace locshade::paint {

// Messages are read by the stroke log's reader (edit/json_reader.h), whose
// documents keep the text's order: the first bad field is the one named.
using json = nlohmann::ordered_json;
using nlohmann::ordered_json;

[[noreturn]] void refuse(const std::string& path, const std::string& message);
// A value as messages show it: a string quoted, escaped and cut as text.h's
// quote(); anything else as its JSON text, escaped and cut the same way.
std::string describe(const json& value);
// The member `key` of `object`, or nullptr.
const json* member(const json& object, const char* key);
const json& required(const json& object, const std::string& path, const char* key);
// Refuses members not in `known` (besides "type" and "id").
void onlyFields(const json& object, const std::string& path, std::set<std::string> known);

double finiteNumber(const json& value, const std::string& path);
int intIn(const json& value, const std::string& path, int lo, int hi);
template <int N>
glm::vec<N, double> vec(const json& value, const std::string& path);
extern template glm::vec<2, double> vec<2>(const json&, const std::string&);
extern template glm::vec<3, double> vec<3>(const json&, const std::string&);

// A camera object {eye, target, up, yfov (radians)}, or nullopt for null or absent.
std::optional<render::CameraState> readCamera(const json* value, const std::string& path);
ordered_json cameraJson(const render::CameraState& camera);
// A view name (session/views.h) the page offers: all but "classes" (a
// debugging view); toon when absent.
session::View readView(const json* value, const std::string& path);

}  // namespace locshade::paint
