#pragma once
// The stroke log's brushes and the fields only some of them take
// (docs/stroke-log.md), stated once. The stroke-log reader checks a stroke's
// band, refine, magnitude, strength and iterations against this table and
// words its messages from it ("strokes[0].band: does not apply to an
// intensity stroke (only to light and dark strokes)", "strokes[0].strength:
// must be in (0, 1], got 0"); the writer leaves out what does not apply; the
// painter sends the table to its page (brushTableJson), which builds its
// brush controls from it. A new brush field is one row of kBrushFields plus
// the member of Stroke that keeps it (stroke_log.cpp, storeBrushField).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace locshade::edit {

enum class Brush { Light, Dark, Intensity, Smooth };
inline constexpr std::size_t kBrushCount = 4;

struct BrushName {
  Brush brush;
  std::string_view name;  // the stroke log's spelling
  // Moves a light/shade boundary (the paper's light and dark brushes): its
  // stroke has a footprint band and may be refined.
  bool boundary;
};

// In enum order: kBrushes[i].brush is Brush(i).
inline constexpr std::array<BrushName, kBrushCount> kBrushes{{
    {Brush::Light, "light", true},
    {Brush::Dark, "dark", true},
    {Brush::Intensity, "intensity", false},
    {Brush::Smooth, "smooth", false},
}};

constexpr const BrushName& brushName(Brush brush) {
  return kBrushes[static_cast<std::size_t>(brush)];
}
// The light and dark brushes move a light/shade boundary (and take band, refine).
constexpr bool isBoundary(Brush brush) {
  return brushName(brush).boundary;
}
// The JSON spelling ("light", "intensity", ...).
std::string describe(Brush brush);

inline constexpr int kMaxSmoothIterations = 10'000;

enum class BrushFieldId { Band, Refine, Magnitude, Strength, Iterations };
enum class FieldType {
  Number,   // any finite JSON number
  Integer,  // a number with no fractional part (48, 48.0 and 4.8e1 are 48)
  Boolean,
};
// Where the value of an omitted field comes from.
enum class FieldDefault {
  Required,   // nowhere: the field must be given
  Constant,   // BrushField::constant
  Radius,     // the stroke's radius (band: D − C as wide as C)
  LogRefine,  // the log's "refine" (refines())
};
struct Bound {
  double value;
  bool exclusive;  // the value itself is out of range
};

struct BrushField {
  BrushFieldId id;
  std::string_view name;  // the JSON field of a stroke
  FieldType type;
  std::array<bool, kBrushCount> brushes;                        // brushes[i]: applies to Brush(i)
  std::optional<Bound> min = std::nullopt, max = std::nullopt;  // numbers: none is unbounded
  FieldDefault fallback = FieldDefault::Required;
  double constant = 0.0;  // FieldDefault::Constant: the value
};

namespace detail {
constexpr std::array<bool, kBrushCount> boundaryBrushes() {
  std::array<bool, kBrushCount> out{};
  for (std::size_t i = 0; i < kBrushCount; ++i) out[i] = kBrushes[i].boundary;
  return out;
}
constexpr std::array<bool, kBrushCount> only(Brush brush) {
  std::array<bool, kBrushCount> out{};
  out[static_cast<std::size_t>(brush)] = true;
  return out;
}
}  // namespace detail

// In BrushFieldId order, which is also the order they are checked and written in.
inline constexpr std::array<BrushField, 5> kBrushFields{{
    // The width of D − C in the log's units (the paper's band around the stroke).
    {.id = BrushFieldId::Band,
     .name = "band",
     .type = FieldType::Number,
     .brushes = detail::boundaryBrushes(),
     .min = Bound{0.0, false},
     .fallback = FieldDefault::Radius},
    // Whether the boundary is refined after the solve; overrides the log's.
    {.id = BrushFieldId::Refine,
     .name = "refine",
     .type = FieldType::Boolean,
     .brushes = detail::boundaryBrushes(),
     .fallback = FieldDefault::LogRefine},
    // The offset added inside the footprint (negative darkens).
    {.id = BrushFieldId::Magnitude,
     .name = "magnitude",
     .type = FieldType::Number,
     .brushes = detail::only(Brush::Intensity)},
    // How far each smoothing pass moves an offset toward its neighbours' mean.
    {.id = BrushFieldId::Strength,
     .name = "strength",
     .type = FieldType::Number,
     .brushes = detail::only(Brush::Smooth),
     .min = Bound{0.0, true},
     .max = Bound{1.0, false},
     .fallback = FieldDefault::Constant,
     .constant = 0.5},
    // Smoothing passes; capped so that one stroke cannot take hours.
    {.id = BrushFieldId::Iterations,
     .name = "iterations",
     .type = FieldType::Integer,
     .brushes = detail::only(Brush::Smooth),
     .min = Bound{1.0, false},
     .max = Bound{double(kMaxSmoothIterations), false},
     .fallback = FieldDefault::Constant,
     .constant = 1.0},
}};

constexpr const BrushField& brushField(BrushFieldId id) {
  return kBrushFields[static_cast<std::size_t>(id)];
}
constexpr bool applies(const BrushField& field, Brush brush) {
  return field.brushes[static_cast<std::size_t>(brush)];
}
constexpr bool applies(BrushFieldId id, Brush brush) {
  return applies(brushField(id), brush);
}

// The table for front ends, as compact JSON text: one object per brush in
// enum order,
//   {"name": "light", "boundary": true, "fields": [
//     {"name": "band", "type": "number", "min": 0.0, "min_exclusive": false,
//      "max": null, "max_exclusive": false, "required": false, "default": "radius"},
//     {"name": "refine", "type": "boolean", "required": false, "default": "log.refine"}]}
// with the fields that apply to it in kBrushFields order. "type" is "number",
// "integer" or "boolean"; numbers and integers give "min"/"max" (null:
// unbounded) and whether each bound is itself out of range; "default" is the
// value an omitted field takes: a number, or "radius" (the stroke's radius),
// "log.refine" (the log's "refine"), or null for a required field.
std::string brushTableJson();

}  // namespace locshade::edit
