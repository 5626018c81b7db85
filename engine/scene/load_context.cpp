#include "scene/load_context.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "error.h"

namespace locshade::scene::detail {

void LoadContext::fail(const std::string& where, const std::string& what) const {
  throw Error(escapeControls(file + ": " + abbreviated(where + ": " + what)));
}

std::size_t LoadContext::ref(int value, std::size_t count, const std::string& where,
                             const char* array) const {
  if (value < 0 || static_cast<std::size_t>(value) >= count) {
    fail(where, std::to_string(value) + " is not a valid index into " + array + " (" +
                    std::to_string(count) + " entries)");
  }
  return static_cast<std::size_t>(value);
}

void LoadContext::requireFinite(const std::vector<double>& values, const std::string& where) const {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      fail(where, "value " + std::to_string(i) + " is " + number(values[i]) + ", not finite");
    }
    // Finite in the JSON's double but inf once stored as a float (1e39 as a
    // node translation loaded as inf: tests/scene_hostile_test.cpp).
    if (std::abs(values[i]) > double(std::numeric_limits<float>::max())) {
      fail(where, "value " + std::to_string(i) + " is " + number(values[i]) +
                      ", beyond the 32-bit float range (not finite as a float)");
    }
  }
}

std::string item(const char* array, std::size_t index) {
  return std::string(array) + "[" + std::to_string(index) + "]";
}

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string abbreviated(const std::string& text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t end = std::min(text.find_first_of(" \t\n", i), text.size());
    if (end - i > kMaxMessageWord) {
      out.append(text, i, kMaxMessageWord / 2);
      out += "...(" + std::to_string(end - i) + " characters)";
    } else {
      out.append(text, i, end - i);
    }
    if (end < text.size()) out += text[end];
    i = end + 1;
  }
  return out;
}

}  // namespace locshade::scene::detail
