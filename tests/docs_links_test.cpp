// The documents' links (README.md and docs/*.md): every relative link and
// image names a file inside the repository, every #anchor a heading of its
// target, so a clone can follow each one; and the README links every document.
// Anchors are GitHub's heading slugs: lower case, punctuation and symbols
// dropped, spaces to hyphens, "-1", "-2", ... for repeats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "testing/assets.h"

namespace locshade {
namespace {

namespace fs = std::filesystem;

struct Link {
  int line = 0;
  std::string target;
};

// A line's text outside inline code spans (`...`).
std::string withoutCodeSpans(const std::string& line) {
  std::string out;
  bool inCode = false;
  for (char c : line) {
    if (c == '`') {
      inCode = !inCode;
      continue;
    }
    if (!inCode) out += c;
  }
  return out;
}

// The document's lines outside fenced code blocks, numbered from 1.
std::vector<std::pair<int, std::string>> proseLines(const std::string& text) {
  std::vector<std::pair<int, std::string>> out;
  std::istringstream in(text);
  bool fenced = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const std::size_t first = line.find_first_not_of(' ');
    if (first != std::string::npos && line.compare(first, 3, "```") == 0) {
      fenced = !fenced;
      continue;
    }
    if (!fenced) out.emplace_back(number, line);
  }
  return out;
}

// The targets of "](target)" in a line: no parentheses or white space inside.
// (Scanned by hand: std::regex trips GCC 12's -Wmaybe-uninitialized in the
// sanitizer build.)
std::vector<std::string> targetsIn(const std::string& prose) {
  std::vector<std::string> out;
  for (std::size_t at = prose.find("]("); at != std::string::npos; at = prose.find("](", at + 1)) {
    const std::size_t begin = at + 2;
    std::size_t end = begin;
    while (end < prose.size() && prose[end] != ')' && prose[end] != '(' &&
           !std::isspace(static_cast<unsigned char>(prose[end])))
      ++end;
    if (end > begin && end < prose.size() && prose[end] == ')')
      out.push_back(prose.substr(begin, end - begin));
  }
  return out;
}

std::vector<Link> linksOf(const std::string& text) {
  std::vector<Link> out;
  for (const auto& [number, line] : proseLines(text))
    for (std::string& target : targetsIn(withoutCodeSpans(line)))
      out.push_back({number, std::move(target)});
  return out;
}

// `text` with each inline link [label](target) replaced by its label.
std::string withoutLinkTargets(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t close = text[i] == '[' ? text.find(']', i) : std::string::npos;
    if (close != std::string::npos && close + 1 < text.size() && text[close + 1] == '(') {
      const std::size_t end = text.find(')', close + 2);
      if (end != std::string::npos) {
        out += text.substr(i + 1, close - i - 1);
        i = end + 1;
        continue;
      }
    }
    out += text[i++];
  }
  return out;
}

// The code point at text[i] (UTF-8), advancing i past it.
char32_t nextCodePoint(const std::string& text, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  const std::size_t extra = b < 0x80 ? 0 : b < 0xE0 ? 1 : b < 0xF0 ? 2 : 3;
  char32_t c = extra == 0 ? b : extra == 1 ? (b & 0x1Fu) : extra == 2 ? (b & 0x0Fu) : (b & 0x07u);
  for (std::size_t k = 1; k <= extra && i + k < text.size(); ++k)
    c = (c << 6) | (byte(i + k) & 0x3Fu);
  i += extra + 1;
  return c;
}

void appendUtf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

// GitHub's slug of a heading. Of the non-ASCII characters only Latin and
// Greek letters are kept (GitHub keeps every letter and digit, and drops
// symbols such as × and →; the documents use no other letters).
std::string slug(std::string heading) {
  heading = withoutLinkTargets(heading);
  std::string out;
  for (std::size_t i = 0; i < heading.size();) {
    const char32_t c = nextCodePoint(heading, i);
    if (c < 0x80) {
      if (std::isalnum(static_cast<int>(c)) || c == '_' || c == '-')
        out += static_cast<char>(std::tolower(static_cast<int>(c)));
      else if (c == ' ')
        out += '-';
    } else if ((c >= 0xC0 && c <= 0x24F && c != 0xD7 && c != 0xF7) || (c >= 0x370 && c <= 0x3FF)) {
      appendUtf8(out, c);
    }
  }
  return out;
}

std::set<std::string> anchorsOf(const std::string& text) {
  std::set<std::string> anchors;
  std::map<std::string, int> seen;
  for (const auto& [number, line] : proseLines(text)) {
    const std::size_t hashes = line.find_first_not_of('#');
    if (hashes == 0 || hashes > 6 || hashes == std::string::npos || line[hashes] != ' ') continue;
    const std::string base = slug(line.substr(hashes + 1));
    const int repeat = seen[base]++;
    anchors.insert(repeat == 0 ? base : base + "-" + std::to_string(repeat));
  }
  return anchors;
}

std::vector<fs::path> documents() {
  std::vector<fs::path> out{testing::sourceDir() / "README.md"};
  for (const fs::directory_entry& e : fs::directory_iterator(testing::sourceDir() / "docs"))
    if (e.path().extension() == ".md") out.push_back(e.path());
  std::sort(out.begin() + 1, out.end());
  return out;
}

bool inside(const fs::path& path, const fs::path& root) {
  const fs::path rel = path.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

TEST(DocsLinks, slugFollowsGitHub) {
  EXPECT_EQ(slug("Requests (client → server)"), "requests-client--server");
  EXPECT_EQ(slug("Bake to MToon (`--bake mtoon`)"), "bake-to-mtoon---bake-mtoon");
  EXPECT_EQ(slug("The painter's server"), "the-painters-server");
  EXPECT_EQ(slug("report.json, format 3"), "reportjson-format-3");
  EXPECT_EQ(slug("L·N × 2 in [0, 1]"), "ln--2-in-0-1");
  EXPECT_EQ(slug("See [the log](stroke-log.md)"), "see-the-log");
  EXPECT_EQ(anchorsOf("# A\n## A\n```\n# not a heading\n```\n### A\n"),
            (std::set<std::string>{"a", "a-1", "a-2"}));
}

TEST(DocsLinks, everyRelativeLinkAndAnchorResolvesInsideTheRepository) {
  const fs::path root = fs::weakly_canonical(testing::sourceDir());
  std::map<fs::path, std::set<std::string>> anchors;
  const auto anchorsIn = [&](const fs::path& file) -> const std::set<std::string>& {
    auto it = anchors.find(file);
    if (it == anchors.end()) it = anchors.emplace(file, anchorsOf(testing::readFile(file))).first;
    return it->second;
  };
  std::size_t checked = 0;
  for (const fs::path& doc : documents()) {
    const std::string name = doc.lexically_relative(testing::sourceDir()).string();
    for (const Link& link : linksOf(testing::readFile(doc))) {
      const std::string where = name + ":" + std::to_string(link.line) + ": (" + link.target + ")";
      if (link.target.find("://") != std::string::npos || link.target.starts_with("mailto:"))
        continue;
      ++checked;
      const std::size_t hash = link.target.find('#');
      const std::string path = link.target.substr(0, hash);
      const std::string anchor = hash == std::string::npos ? "" : link.target.substr(hash + 1);
      const fs::path file = fs::weakly_canonical(path.empty() ? doc : doc.parent_path() / path);
      if (!inside(file, root)) {
        ADD_FAILURE() << where << ": leaves the repository (" << file << ")";
        continue;
      }
      if (!fs::exists(file)) {
        ADD_FAILURE() << where << ": no such file " << file;
        continue;
      }
      if (anchor.empty()) continue;
      if (file.extension() != ".md") {
        ADD_FAILURE() << where << ": an anchor into a file that is not Markdown";
        continue;
      }
      const std::set<std::string>& known = anchorsIn(file);
      if (!known.count(anchor)) {
        std::string list;
        for (const std::string& a : known) list += " " + a;
        ADD_FAILURE() << where << ": no heading with anchor #" << anchor << " in " << file
                      << "; its anchors:" << list;
      }
    }
  }
  EXPECT_GT(checked, 50u) << "the link pattern found almost no links";
}

TEST(DocsLinks, readmeLinksEveryDocument) {
  std::set<std::string> linked;
  for (const Link& link : linksOf(testing::readFile(testing::sourceDir() / "README.md")))
    linked.insert(link.target.substr(0, link.target.find('#')));
  for (const fs::path& doc : documents()) {
    if (doc.filename() == "README.md") continue;
    const std::string rel = "docs/" + doc.filename().string();
    EXPECT_TRUE(linked.count(rel)) << "README.md does not link " << rel;
  }
}

}  // namespace
}  // namespace locshade
