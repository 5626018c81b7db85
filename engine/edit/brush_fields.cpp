#include "edit/brush_fields.h"

#include <cstdint>

#include <nlohmann/json.hpp>

namespace locshade::edit {

namespace {

using Json = nlohmann::ordered_json;

// The tables are indexed by their enums.
constexpr bool inEnumOrder() {
  for (std::size_t i = 0; i < kBrushes.size(); ++i)
    if (kBrushes[i].brush != static_cast<Brush>(i)) return false;
  for (std::size_t i = 0; i < kBrushFields.size(); ++i)
    if (kBrushFields[i].id != static_cast<BrushFieldId>(i)) return false;
  return true;
}
static_assert(inEnumOrder(), "kBrushes and kBrushFields must follow their enums' order");

std::string_view typeName(FieldType type) {
  switch (type) {
    case FieldType::Number:
      return "number";
    case FieldType::Integer:
      return "integer";
    case FieldType::Boolean:
      return "boolean";
  }
  return "?";
}

// Integers' bounds and defaults are written as integers.
Json numberJson(const BrushField& field, double value) {
  if (field.type == FieldType::Integer) return static_cast<std::int64_t>(value);
  return value;
}

Json boundJson(const BrushField& field, const std::optional<Bound>& bound) {
  return bound ? numberJson(field, bound->value) : Json(nullptr);
}

Json defaultJson(const BrushField& field) {
  switch (field.fallback) {
    case FieldDefault::Required:
      return nullptr;
    case FieldDefault::Constant:
      if (field.type == FieldType::Boolean) return field.constant != 0.0;
      return numberJson(field, field.constant);
    case FieldDefault::Radius:
      return "radius";
    case FieldDefault::LogRefine:
      return "log.refine";
  }
  return nullptr;
}

Json fieldJson(const BrushField& field) {
  Json out = {{"name", field.name}, {"type", typeName(field.type)}};
  if (field.type != FieldType::Boolean) {
    out["min"] = boundJson(field, field.min);
    out["min_exclusive"] = field.min && field.min->exclusive;
    out["max"] = boundJson(field, field.max);
    out["max_exclusive"] = field.max && field.max->exclusive;
  }
  out["required"] = field.fallback == FieldDefault::Required;
  out["default"] = defaultJson(field);
  return out;
}

}  // namespace

std::string describe(Brush brush) {
  return std::string(brushName(brush).name);
}

std::string brushTableJson() {
  Json brushes = Json::array();
  for (const BrushName& brush : kBrushes) {
    Json fields = Json::array();
    for (const BrushField& field : kBrushFields)
      if (applies(field, brush.brush)) fields.push_back(fieldJson(field));
    brushes.push_back(
        {{"name", brush.name}, {"boundary", brush.boundary}, {"fields", std::move(fields)}});
  }
  return brushes.dump();
}

}  // namespace locshade::edit
