#pragma once
// Text from an input as messages show it. A glTF node name, a stroke's
// target or a painter message's string is quoted, every control character in
// it escaped and it is cut to a bounded length with its total length said, so
// a hostile name can neither drive a terminal (an ESC sequence that retitles
// the window or clears the screen) nor flood it (a 100 KB name). One helper
// for the glTF loader, the stroke log, the session's messages and the
// painter's error replies; cli/ also passes every whole message through
// escapeControls before printing it.
//
// Escaped: C0 controls and DEL as \xHH (\n, \t and \r by name), C1 controls
// (U+0080..U+009F, which terminals also obey: U+009B is CSI) and the
// bidirectional overrides and isolates (U+202A..U+202E, U+2066..U+2069: text
// that displays in another order than it reads) as \uHHHH, and bytes that are
// not UTF-8 as \xHH. Everything else is kept as written.
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace locshade {

// Characters of a quoted name shown before it is cut: a name is recognisable
// by then, and a message of several names stays on a line or two.
inline constexpr std::size_t kMaxQuotedChars = 60;

namespace text_detail {

// The length of the UTF-8 sequence starting at text[i] (1 .. 4), or 0 when
// the bytes there are not one (a stray continuation byte, an overlong or
// truncated sequence, a surrogate or a value past U+10FFFF).
inline std::size_t utf8Length(std::string_view text, std::size_t i, std::uint32_t& code) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  const unsigned char b = byte(0);
  std::size_t n = 0;
  if (b < 0x80) {
    code = b;
    return 1;
  }
  if (b >= 0xC2 && b <= 0xDF) {
    n = 2;
    code = b & 0x1Fu;
  } else if (b >= 0xE0 && b <= 0xEF) {
    n = 3;
    code = b & 0x0Fu;
  } else if (b >= 0xF0 && b <= 0xF4) {
    n = 4;
    code = b & 0x07u;
  } else {
    return 0;
  }
  if (text.size() - i < n) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(k) & 0xC0u) != 0x80u) return 0;
    code = (code << 6) | (byte(k) & 0x3Fu);
  }
  const bool overlong = (n == 3 && code < 0x800) || (n == 4 && code < 0x10000);
  if (overlong || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return n;
}

inline void appendHex(std::string& out, const char* prefix, std::uint32_t value, int digits) {
  constexpr char kHex[] = "0123456789abcdef";
  out += prefix;
  for (int d = digits - 1; d >= 0; --d) out += kHex[(value >> (4 * d)) & 15u];
}

// Appends the character at text[i] (escaped when it must be) and returns the
// bytes it took. inQuotes: '"' and '\' are escaped too; keepNewlines: '\n'
// stays a line break.
inline std::size_t appendSafe(std::string& out, std::string_view text, std::size_t i, bool inQuotes,
                              bool keepNewlines) {
  std::uint32_t code = 0;
  const std::size_t n = utf8Length(text, i, code);
  if (n == 0) {
    appendHex(out, "\\x", static_cast<unsigned char>(text[i]), 2);
    return 1;
  }
  if (code == '\n' && keepNewlines) {
    out += '\n';
  } else if (code == '\n') {
    out += "\\n";
  } else if (code == '\t') {
    out += "\\t";
  } else if (code == '\r') {
    out += "\\r";
  } else if (code < 0x20 || code == 0x7F) {
    appendHex(out, "\\x", code, 2);
  } else if ((code >= 0x80 && code <= 0x9F) || (code >= 0x202A && code <= 0x202E) ||
             (code >= 0x2066 && code <= 0x2069)) {
    appendHex(out, "\\u", code, 4);
  } else if (inQuotes && (code == '"' || code == '\\')) {
    out += '\\';
    out += static_cast<char>(code);
  } else {
    out.append(text, i, n);
  }
  return n;
}

}  // namespace text_detail

// `text` in double quotes with the escapes above ('"' and '\' as \" and \\);
// past `max` characters (UTF-8 code points, an invalid byte counting one) it
// is cut there and the total said: "\"abc...\" (100000 characters)".
inline std::string quote(std::string_view text, std::size_t max = kMaxQuotedChars) {
  std::string out = "\"";
  std::size_t chars = 0, i = 0;
  while (i < text.size() && chars < max) {
    i += text_detail::appendSafe(out, text, i, true, false);
    ++chars;
  }
  if (i == text.size()) return out + "\"";
  std::uint32_t code = 0;
  std::size_t total = chars;
  for (; i < text.size(); ++total) {
    const std::size_t n = text_detail::utf8Length(text, i, code);
    i += n == 0 ? 1 : n;
  }
  return out + "...\" (" + std::to_string(total) + " characters)";
}

// Names listed in a message ("the scene has ..."): each quote(), at most
// `maxNames` of them, then how many there are in all: "\"a\", \"b\", ...
// (120 names in all)". `names` is any range of string-like values.
inline constexpr std::size_t kMaxListedNames = 20;
template <class Names>
std::string quoteList(const Names& names, std::size_t maxNames = kMaxListedNames) {
  std::string out;
  std::size_t count = 0;
  for (const auto& name : names) {
    if (count < maxNames) out += (count == 0 ? "" : ", ") + quote(name);
    ++count;
  }
  if (count > maxNames) out += ", ... (" + std::to_string(count) + " names in all)";
  return out;
}

// A number as messages show it: the shortest text that reads back to the
// same double ("0.1", "1e+300", "inf").
inline std::string formatNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// `text` with the escapes above and nothing else changed (no quotes, no
// cut): for a whole message before it reaches a terminal or a log.
// keepNewlines: a message of several lines stays so.
inline std::string escapeControls(std::string_view text, bool keepNewlines = true) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();)
    i += text_detail::appendSafe(out, text, i, false, keepNewlines);
  return out;
}

}  // namespace locshade
