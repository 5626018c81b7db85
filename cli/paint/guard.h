#pragma once
// Which requests locshade-paint's server answers, decided from the request
// line and headers alone (no sockets here, so every rule is unit-tested):
// the token as the first path segment, Host and Origin naming the server
// itself (DNS rebinding), each once, a fixed table of static files, GET only,
// no body; and how many connections are served at once (ConnectionSlots).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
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
  // How many times the request carries each header the checks read: a
  // second Host or Origin would be one the check did not read, so a
  // repeated one is refused (as is a repeated Sec-WebSocket-Key).
  std::size_t hostHeaders = 1, originHeaders = 0, webSocketKeyHeaders = 0;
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

// The server's connections, at most `capacity` at once. A connection is
// idle while it waits for the first byte of its next request, busy while it
// reads or answers one, or a WebSocket (a page may sit idle for as long as
// its artist thinks). Idle connections are closed sooner than busy ones
// (kIdleDeadline, kBusyDeadline), and a new client that finds every slot
// taken gets the slot of the longest-idle connection, which is closed; only
// when none is idle (every slot busy or a WebSocket) is it refused, with an
// HTTP 503 and Retry-After. So idle connections (32 of them once locked a
// client out for 11 s) never keep a real client waiting.
class ConnectionSlots {
 public:
  using Clock = std::chrono::steady_clock;
  enum class State { Idle, Busy, WebSocket };
  static constexpr auto kIdleDeadline = std::chrono::seconds(3);
  static constexpr auto kBusyDeadline = std::chrono::seconds(10);

  explicit ConnectionSlots(std::size_t capacity) : capacity_(capacity) {}
  struct Admission {
    bool admitted = false;          // false: answer 503 and close
    std::optional<int> closeFirst;  // admitted in the slot of this connection: close it
  };
  // A new connection `id` (admitted idle), at `now`.
  Admission admit(int id, Clock::time_point now);
  // Its state from `now` (a connection closed by admit or expired is gone:
  // nothing happens).
  void set(int id, State state, Clock::time_point now);
  void release(int id);
  // The connections past their deadline at `now`, removed from the table
  // (the caller closes them).
  std::vector<int> expired(Clock::time_point now);
  std::size_t size() const { return slots_.size(); }

 private:
  struct Slot {
    int id;
    State state;
    Clock::time_point since;
  };
  std::size_t capacity_;
  std::vector<Slot> slots_;
};

// 32 hex digits from the operating system's random source (std::random_device,
// /dev/urandom on Linux): 128 bits, not guessable by a page on another origin.
std::string randomToken();

}  // namespace locshade::paint
