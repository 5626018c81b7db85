#pragma once
// Which requests locshade-paint's server answers, decided from the request
// line and headers alone (no sockets here, so every rule is unit-tested):
// the token as the first path segment, Host and Origin naming the server
// itself (DNS rebinding), a fixed table of static files, GET only, no body.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace locshade::paint {

struct StaticFile {
  std::string_view path;  // after "/TOKEN/": "" (the page), "paint/paint.js", ...
  std::string_view contentType;
  std::string_view body;
};

// The page's files, compiled into the binary (static_files.cpp, generated
// from web/paint/ by cmake/embed_files.cmake).
const std::vector<StaticFile>& staticFiles();

struct Request {
  std::string_view method;  // "GET", ...
  std::string_view target;  // the request target as sent: "/TOKEN/paint/paint.js?x"
  std::string_view host;    // the Host header ("" when absent)
  std::string_view origin;  // the Origin header ("" when absent)
  bool upgrade = false;     // a WebSocket upgrade request
  std::uint64_t bodyBytes = 0;
};

struct Verdict {
  int status = 200;                  // HTTP status: 200, or the refusal
  std::string reason;                // why, for the response body (refusals)
  const StaticFile* file = nullptr;  // a file to send (status 200, not a socket)
  bool webSocket = false;            // accept the upgrade (status 200)
};

class Guard {
 public:
  // `token`: the secret path segment; `hosts`: the names the server answers
  // to ("127.0.0.1", "localhost", ...), each accepted with ":port". The
  // loopback names among them ("127.0.0.1", "localhost", "::1") are accepted
  // at any port too: a forwarded port (ssh -L 8080:127.0.0.1:PORT) reaches
  // the server under the forward's port, and is loopback still. DNS
  // rebinding needs a name of the attacker's, which stays refused.
  Guard(std::string token, std::vector<std::string> hosts, std::uint16_t port);
  Verdict check(const Request& request) const;
  const std::string& token() const { return token_; }

 private:
  bool hostAllowed(std::string_view host) const;
  bool originAllowed(std::string_view origin) const;
  bool tokenMatches(std::string_view segment) const;

  std::string token_;
  std::vector<std::string> hosts_;     // "name:port"
  std::vector<std::string> loopback_;  // loopback names among them, IPv6 in brackets
};

// 32 hex digits from the operating system's random source (std::random_device,
// /dev/urandom on Linux): 128 bits, not guessable by a page on another origin.
std::string randomToken();

}  // namespace locshade::paint
