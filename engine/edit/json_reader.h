#pragma once
// The one strict JSON reader of locshade's inputs: stroke logs
// (edit::parseStrokeLog, parseStroke) and the painter's messages
// (cli/paint/protocol.h) are read by the same rules, so a stroke the painter
// accepts is one a log may hold, and the other way round.
//
// Rules (docs/stroke-log.md "JSON"): RFC 8259 strictly (no comments, no
// trailing commas, one value); a key given twice in one object is an error
// (nlohmann's own parser lets the last one win); nesting deeper than
// `maxDepth` containers, a number past double precision (1e400) or one that
// underflows to 0 (1e-400), more than kMaxObjectFields fields in one object
// and more than kMaxJsonValues values in all are errors, found while parsing,
// before they take memory. The arrays a stroke's samples live in are capped
// as a log's are (kMaxSamplesPerStroke per stroke; a log's strokes at
// kMaxStrokes and kMaxSamples samples in all).
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace locshade::edit {

// Which arrays of the document hold strokes and samples.
enum class JsonShape {
  Log,      // a stroke log: "strokes", and each stroke's "samples"
  Stroke,   // one stroke: its "samples"
  Message,  // a painter message: "stroke"'s "samples", and "points" (a stroke's screen points)
};

// The document, its objects in the text's order. A refusal throws
// locshade::Error "<prefix><path>: <what>" (control characters escaped),
// the path naming the value under `root` (e.g. root "strokes[3]" gives
// "strokes[3].samples[2]"); a refusal of the whole text has the path `root`.
nlohmann::ordered_json readStrictJson(std::string_view text, JsonShape shape,
                                      std::string_view prefix, const std::string& root = "",
                                      int maxDepth = 64);

// ".radius" (or "radius" first in a path), or ["odd key"] (quoted, text.h)
// for a key that is not a plain identifier: how paths name object members.
std::string jsonKeyPart(std::string_view key, bool first);

}  // namespace locshade::edit
