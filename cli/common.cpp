#include "common.h"

#include <cctype>
#include <cstdio>
#include <vector>

#include "edit/spelling.h"
#include "text.h"

namespace locshade::cli {
namespace {

// Every long and short option name of `app`, with its dashes.
std::vector<std::string> optionNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& n : option->get_lnames()) names.push_back("--" + n);
    for (const std::string& n : option->get_snames()) names.push_back("-" + n);
  }
  return names;
}

std::string suggestion(const CLI::App& app, const std::string& word) {
  const std::vector<std::string> names = optionNames(app);
  std::vector<std::string_view> views(names.begin(), names.end());
  const std::string close = edit::closestWord(word, views);
  return close.empty() ? "" : " (did you mean " + close + "?)";
}

const char* programName = "locshade-replay";

}  // namespace

void setProgramName(const char* name) {
  programName = name;
}

// Names in messages are quoted and escaped where they are made (text.h);
// this escapes whatever else reached the message (a path, a library's text).
void printError(std::string_view message) {
  const std::string safe = escapeControls(message);
  std::fprintf(stderr, "%s: error: %s\n", programName, safe.c_str());
}

void printWarning(std::string_view message) {
  const std::string safe = escapeControls(message);
  std::fprintf(stderr, "%s: warning: %s\n", programName, safe.c_str());
}

int handleParseError(const CLI::App& app, const CLI::ParseError& error) {
  if (error.get_exit_code() == 0) return app.exit(error);  // --help, --version
  std::string message = error.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&error)) {
    message.clear();
    for (const std::string& extra : app.remaining()) {
      message += (message.empty() ? "" : "; ");
      message += extra.starts_with("-") ? "unknown option " + extra + suggestion(app, extra)
                                        : "unexpected argument '" + extra + "'";
    }
    if (message.empty()) message = error.what();
  }
  printError(message + "\nrun '" + app.get_name() + " --help' for usage and examples");
  return kExitInvalid;
}

void parseSize(const std::string& text, std::uint32_t& width, std::uint32_t& height) {
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw Error("--size: expected WIDTHxHEIGHT such as 1280x720, got '" + text + "'");
  width = w;
  height = h;
}

std::uint64_t parseMemorySize(std::string_view option, const std::string& text) {
  double value = 0.0;
  int used = 0;
  const auto bad = [&] {
    return Error(std::string(option) + ": expected a size such as 4GiB, 512MiB or 8G, got " +
                 quote(text));
  };
  if (std::sscanf(text.c_str(), "%lf%n", &value, &used) != 1 || !(value > 0.0)) throw bad();
  std::string unit = text.substr(static_cast<std::size_t>(used));
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit.ends_with("IB"))
    unit.erase(unit.size() - 2);
  else if (unit.size() > 1 && unit.ends_with("B"))
    unit.pop_back();
  double scale = 1.0;
  if (unit == "K")
    scale = 1024.0;
  else if (unit == "M")
    scale = 1024.0 * 1024.0;
  else if (unit == "G")
    scale = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "T")
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else if (!unit.empty() && unit != "B")
    throw bad();
  const double bytes = value * scale;
  if (!(bytes >= 1.0 && bytes < 1.8e19)) throw bad();  // inside uint64
  return static_cast<std::uint64_t>(bytes);
}

std::string chooseFrom(std::string_view option, const std::string& value,
                       std::initializer_list<std::string_view> allowed) {
  for (std::string_view a : allowed)
    if (value == a) return value;
  std::string list;
  for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  const std::string close = edit::closestWord(value, allowed);
  throw Error(std::string(option) + ": expected one of " + list + ", got '" + value + "'" +
              (close.empty() ? "" : " (did you mean " + close + "?)"));
}

std::optional<render::UpAxis> parseUpAxis(const std::string& text) {
  const std::string axis = chooseFrom("--up", text, {"auto", "y", "z"});
  if (axis == "auto") return std::nullopt;
  return axis == "z" ? render::UpAxis::Z : render::UpAxis::Y;
}

}  // namespace locshade::cli
