#include "edit/json_reader.h"

#include <algorithm>
#include <vector>

#include "edit/stroke_log.h"
#include "error.h"
#include "text.h"

namespace locshade::edit {
namespace {

using Json = nlohmann::ordered_json;

// Thrown inside this file only; readStrictJson turns it into a locshade::Error.
struct FieldError {
  std::string path;  // under the document's root; empty: the whole document
  std::string message;
};

[[noreturn]] void fail(std::string path, std::string message) {
  throw FieldError{std::move(path), std::move(message)};
}

bool hasNonzeroDigit(std::string_view literal) {
  for (char c : literal) {
    if (c == 'e' || c == 'E') break;
    if (c >= '1' && c <= '9') return true;
  }
  return false;
}

// A SAX handler that builds an ordered_json document while tracking the path
// of the value being read, so that every error names its field. It refuses
// duplicate keys, too deep nesting, number under/overflow and oversized
// inputs before they take memory.
class DomBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  DomBuilder(JsonShape shape, int maxDepth) : shape_(shape), maxDepth_(maxDepth) {}

  Json root;

  bool null() { return push(Json(nullptr)); }
  bool boolean(bool value) { return push(Json(value)); }
  bool number_integer(number_integer_t value) { return push(Json(value)); }
  bool number_unsigned(number_unsigned_t value) { return push(Json(value)); }
  bool number_float(number_float_t value, const string_t& literal) {
    // nlohmann turns 1e-400 into 0 silently; we refuse it.
    if (value == 0.0 && hasNonzeroDigit(literal))
      fail(nextPath(), "number " + literal + " underflows double precision (it would read as 0)");
    return push(Json(value));
  }
  bool string(string_t& value) { return push(Json(std::move(value))); }
  bool binary(binary_t&) { fail(nextPath(), "binary values are not JSON"); }

  bool start_object(std::size_t) { return open(Json::object()); }
  bool key(string_t& name) {
    Frame& frame = frames_.back();
    if (frame.node->contains(name)) {
      const std::string base = containerPath();
      fail(base + jsonKeyPart(name, base.empty()), "duplicate key");
    }
    if (frame.node->size() >= kMaxObjectFields)
      fail(containerPath(),
           "more than " + std::to_string(kMaxObjectFields) + " fields in one object");
    frame.key = std::move(name);
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_array() { return close(); }

  bool parse_error(std::size_t, const std::string& token, const Json::exception& error) {
    if (error.id == 406)  // out_of_range: the number overflows a double
      fail(nextPath(), "number " + (token.size() > 40 ? token.substr(0, 40) + "..." : token) +
                           " is out of range of double precision");
    std::string what = error.what();
    if (const auto end = what.find("] "); end != std::string::npos) what.erase(0, end + 2);
    const std::string where = nextPath();
    fail("", "invalid JSON: " + what + (where.empty() ? "" : " (in " + where + ")"));
  }

 private:
  enum class Role { Other, Strokes, Samples };
  struct Frame {
    Json* node;
    Role role = Role::Other;
    std::string key;        // objects: the key of the member being read
    std::size_t count = 0;  // arrays: elements started so far
  };

  // The path of the current container (frames_ all open).
  std::string containerPath() const {
    std::string path;
    for (std::size_t i = 0; i + 1 < frames_.size(); ++i) path += part(frames_[i], path.empty());
    return path;
  }
  static std::string part(const Frame& frame, bool first) {
    if (frame.node->is_object()) return jsonKeyPart(frame.key, first);
    return "[" + std::to_string(frame.count == 0 ? 0 : frame.count - 1) + "]";
  }
  // The path of the value about to be added.
  std::string nextPath() const {
    if (frames_.empty()) return "";
    std::string path = containerPath();
    const Frame& top = frames_.back();
    if (top.node->is_object()) return path + jsonKeyPart(top.key, path.empty());
    return path + "[" + std::to_string(top.count) + "]";
  }

  bool push(Json&& value) {
    add(std::move(value));
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }
  bool open(Json&& container) {
    if (frames_.size() >= static_cast<std::size_t>(maxDepth_))
      fail("", "JSON nested deeper than " + std::to_string(maxDepth_) + " levels");
    const Role role = roleOfNext(container.is_array());
    Json* node = add(std::move(container));
    frames_.push_back(Frame{node, role});
    return true;
  }

  // Whether the array about to open holds strokes or one stroke's samples.
  Role roleOfNext(bool isArray) const {
    if (!isArray) return Role::Other;
    const auto inObject = [&](std::size_t depth, const char* key) {
      return frames_.size() == depth && frames_[depth - 1].node->is_object() &&
             frames_[depth - 1].key == key;
    };
    switch (shape_) {
      case JsonShape::Stroke:
        return inObject(1, "samples") ? Role::Samples : Role::Other;
      case JsonShape::Message:
        if (inObject(1, "points")) return Role::Samples;
        return inObject(2, "samples") && frames_[0].key == "stroke" ? Role::Samples : Role::Other;
      case JsonShape::Log:
        if (inObject(1, "strokes")) return Role::Strokes;
        return frames_.size() == 3 && frames_[1].role == Role::Strokes && inObject(3, "samples")
                   ? Role::Samples
                   : Role::Other;
    }
    return Role::Other;
  }

  Json* add(Json&& value) {
    if (++values_ > kMaxJsonValues)
      fail("", "more than " + std::to_string(kMaxJsonValues) + " JSON values");
    if (frames_.empty()) {
      root = std::move(value);
      return &root;
    }
    Frame& top = frames_.back();
    if (top.node->is_object()) {
      auto& members = top.node->get_ref<Json::object_t&>();
      return &members.emplace(top.key, std::move(value)).first->second;
    }
    checkCaps(top);
    ++top.count;
    top.node->push_back(std::move(value));
    return &top.node->back();
  }

  void checkCaps(const Frame& array) {
    if (array.role == Role::Strokes && array.count >= kMaxStrokes)
      fail("strokes", "more than " + std::to_string(kMaxStrokes) + " strokes");
    if (array.role != Role::Samples) return;
    if (array.count >= kMaxSamplesPerStroke)
      fail(containerPath(),
           "more than " + std::to_string(kMaxSamplesPerStroke) + " samples (the cap per stroke)");
    if (++samples_ > kMaxSamples)
      fail(containerPath(), "more than " + std::to_string(kMaxSamples) +
                                " samples in the log (the cap for all strokes)");
  }

  JsonShape shape_;
  int maxDepth_;
  std::vector<Frame> frames_;
  std::size_t values_ = 0;
  std::size_t samples_ = 0;
};

}  // namespace

std::string jsonKeyPart(std::string_view key, bool first) {
  const bool plain =
      !key.empty() && key.size() <= 64 && std::all_of(key.begin(), key.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_';
      });
  if (plain) return first ? std::string(key) : "." + std::string(key);
  return "[" + quote(key) + "]";
}

nlohmann::ordered_json readStrictJson(std::string_view text, JsonShape shape,
                                      std::string_view prefix, const std::string& root,
                                      int maxDepth) {
  DomBuilder dom(shape, maxDepth);
  try {
    if (!Json::sax_parse(text.begin(), text.end(), &dom)) fail("", "invalid JSON");
  } catch (const FieldError& e) {
    const std::string path = e.path.empty() ? root
                             : root.empty() ? e.path
                                            : root + (e.path[0] == '[' ? "" : ".") + e.path;
    throw Error(
        escapeControls(std::string(prefix) + (path.empty() ? "" : path + ": ") + e.message));
  }
  return std::move(dom.root);
}

}  // namespace locshade::edit
