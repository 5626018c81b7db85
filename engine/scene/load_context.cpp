#include "scene/load_context.h"

#include <cmath>
#include <sstream>

#include "error.h"

namespace locshade::scene::detail {

void LoadContext::fail(const std::string& where, const std::string& what) const {
  throw Error(file + ": " + where + ": " + what);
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

}  // namespace locshade::scene::detail
