#include "paint/guard.h"

#include <random>

namespace locshade::paint {

Guard::Guard(std::string token, std::vector<std::string> hosts, std::uint16_t port)
    : token_(std::move(token)) {
  for (const std::string& host : hosts) {
    // An IPv6 literal is written in brackets in Host and Origin.
    const bool v6 = host.find(':') != std::string::npos && host.front() != '[';
    const std::string name = v6 ? "[" + host + "]" : host;
    hosts_.push_back(name + ":" + std::to_string(port));
    if (name == "127.0.0.1" || name == "localhost" || name == "[::1]") loopback_.push_back(name);
  }
}

bool Guard::hostAllowed(std::string_view host) const {
  for (const std::string& h : hosts_)
    if (host == h) return true;
  // A loopback name at any port ("localhost:8080" through a forward), or
  // without one (a forward to port 80).
  for (const std::string& name : loopback_) {
    if (host == name) return true;
    if (host.size() <= name.size() + 1 || host.substr(0, name.size()) != name ||
        host[name.size()] != ':')
      continue;
    const std::string_view port = host.substr(name.size() + 1);
    if (port.size() <= 5 && port.find_first_not_of("0123456789") == std::string_view::npos)
      return true;
  }
  return false;
}

bool Guard::originAllowed(std::string_view origin) const {
  if (origin.empty()) return true;  // not a browser (browsers always send it on a WebSocket)
  constexpr std::string_view scheme = "http://";
  if (origin.substr(0, scheme.size()) != scheme) return false;
  return hostAllowed(origin.substr(scheme.size()));
}

// Every byte compared whatever the first difference, so response times do
// not say how much of a guess was right.
bool Guard::tokenMatches(std::string_view segment) const {
  if (segment.size() != token_.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < segment.size(); ++i)
    diff |= static_cast<unsigned char>(segment[i] ^ token_[i]);
  return diff == 0;
}

Verdict Guard::check(const Request& r) const {
  const auto refuse = [](int status, std::string reason) {
    Verdict v;
    v.status = status;
    v.reason = std::move(reason);
    return v;
  };
  if (!hostAllowed(r.host))
    return refuse(403, "the Host header must name this server (" + hosts_.front() +
                           (loopback_.empty() ? "" : ", or a loopback name at any port") + ")");
  if (!originAllowed(r.origin)) return refuse(403, "requests from another origin are refused");
  std::string_view path = r.target.substr(0, r.target.find('?'));
  if (path.empty() || path[0] != '/') return refuse(400, "the request target must be a path");
  path.remove_prefix(1);
  const std::size_t slash = path.find('/');
  if (slash == std::string_view::npos || !tokenMatches(path.substr(0, slash)))
    return refuse(403, "a wrong or missing token (use the URL locshade-paint printed)");
  const std::string_view rest = path.substr(slash + 1);
  if (r.method != "GET" && !(r.method == "HEAD" && !r.upgrade))
    return refuse(405, "only GET is served");
  if (r.bodyBytes > 0) return refuse(413, "requests carry no body");
  if (rest == "ws") {
    if (!r.upgrade) return refuse(426, "ws is the WebSocket: send an upgrade request");
    Verdict v;
    v.webSocket = true;
    return v;
  }
  if (r.upgrade) return refuse(404, "the WebSocket is at ws");
  for (const StaticFile& file : staticFiles())
    if (rest == file.path) {
      Verdict v;
      v.file = &file;
      return v;
    }
  return refuse(404, "no such file");
}

std::string randomToken() {
  std::random_device device;
  std::string token;
  constexpr char kHex[] = "0123456789abcdef";
  for (int i = 0; i < 4; ++i) {
    const std::uint32_t bits = device();
    for (int nibble = 0; nibble < 8; ++nibble) token += kHex[(bits >> (4 * nibble)) & 15u];
  }
  return token;
}

}  // namespace locshade::paint
