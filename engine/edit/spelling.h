#pragma once
// "Did you mean ...?" for a misspelt field, option or name: the closest of a
// set of known words by edit distance, when it is close enough to be the
// likely intent. Used by the stroke-log reader and the command lines.
#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

namespace locshade::edit {

// Levenshtein distance (insertions, deletions, substitutions of one byte).
std::size_t editDistance(std::string_view a, std::string_view b);

// The known word closest to `word`, if its distance is at most 2 and at most
// one per three letters of `word` (so "x" does not match "y", nor "jpg"
// "png"); the first of equally close ones. Empty when none is close or
// `word` is longer than 64 bytes.
std::string closestWord(std::string_view word, std::span<const std::string_view> known);
std::string closestWord(std::string_view word, std::initializer_list<std::string_view> known);

}  // namespace locshade::edit
