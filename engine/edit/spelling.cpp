#include "edit/spelling.h"

#include <algorithm>
#include <vector>

namespace locshade::edit {

// At most two edits (a transposition, or a missing and a wrong letter:
// "raduis", "frams"), and at most one per three letters of the word, so a
// short word is not "corrected" into an unrelated one ("jpg" is 2 edits from
// "png").
constexpr std::size_t kMaxDistance = 2;

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closestWord(std::string_view word, std::span<const std::string_view> known) {
  if (word.size() > 64) return {};
  const std::size_t limit = std::min(kMaxDistance, std::max<std::size_t>(1, word.size() / 3));
  std::string best;
  std::size_t bestDistance = limit + 1;
  for (std::string_view name : known) {
    const std::size_t d = editDistance(word, name);
    if (d < bestDistance && d < std::max(word.size(), name.size())) {
      best = name;
      bestDistance = d;
    }
  }
  return best;
}

std::string closestWord(std::string_view word, std::initializer_list<std::string_view> known) {
  return closestWord(word, std::span<const std::string_view>(known.begin(), known.size()));
}

}  // namespace locshade::edit
