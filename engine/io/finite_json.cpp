#include "io/finite_json.h"

#include <cmath>
#include <optional>

#include "error.h"
#include "text.h"

namespace locshade::io {
namespace {

std::string describe(double value) {
  return std::isnan(value) ? "nan" : value > 0 ? "+inf" : "-inf";
}

// The path of the first non-finite number under `j` ("" for `j` itself), or
// nullopt. Recursive: a document's depth is what its writer made (exports
// copy a source the loader held to scene::kMaxJsonDepth levels).
template <class Json>
std::optional<std::string> firstNonFinite(const Json& j, double& value) {
  if (j.is_number_float()) {
    value = j.template get<double>();
    if (std::isfinite(value)) return std::nullopt;
    return std::string();
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (auto path = firstNonFinite(j[i], value)) return "[" + std::to_string(i) + "]" + *path;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (auto path = firstNonFinite(it.value(), value)) return "." + it.key() + *path;
  }
  return std::nullopt;
}

template <class Json>
void check(const Json& document, std::string_view what) {
  double value = 0.0;
  const std::optional<std::string> path = firstNonFinite(document, value);
  if (!path) return;
  std::string where = *path;
  if (!where.empty() && where.front() == '.') where.erase(0, 1);
  throw Error(escapeControls(std::string(what) + ": " + (where.empty() ? "the document" : where) +
                             " is " + describe(value) + ", not finite (nothing written)"),
              Error::Kind::Runtime);
}

}  // namespace

void requireFiniteJson(const nlohmann::json& document, std::string_view what) {
  check(document, what);
}

void requireFiniteJson(const nlohmann::ordered_json& document, std::string_view what) {
  check(document, what);
}

void requireFiniteFloats(std::span<const float> values, std::string_view what,
                         std::string_view name, std::size_t perItem) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i])) continue;
    std::string at = "value " + std::to_string(i);
    if (perItem > 0)
      at = "item " + std::to_string(i / perItem) + " component " + std::to_string(i % perItem);
    throw Error(std::string(what) + ": " + std::string(name) + ": " + at + " is " +
                    describe(values[i]) + ", not finite (nothing written)",
                Error::Kind::Runtime);
  }
}

}  // namespace locshade::io
