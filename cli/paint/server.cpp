// Boost.Asio's awaitable.hpp uses std::exchange without including <utility>
// under C++20 (guide/pitfalls.md): include it before any Boost header.
#include <utility>

#include "paint/server.h"

#include <sys/socket.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>

#include "error.h"
#include "paint/guard.h"
#include "text.h"

namespace locshade::paint {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

// A request's header block may be this large (431 past it): browsers send
// well under 2 KiB to a local page.
constexpr std::uint32_t kMaxHeaderBytes = 8 * 1024;
// Connections served at once (a page needs 2-4); what happens past it, and
// how long an HTTP connection may sit idle or half-sent, is
// paint::ConnectionSlots' (guard.h).
constexpr std::size_t kMaxConnections = 32;

// The connection table, and a thread that closes connections past their
// deadline: blocking Asio reads ignore SO_RCVTIMEO, so the socket is shut
// down instead, which makes the blocked read return an error. A socket is
// shut down only while its connection is in the table, under the table's
// lock, and a connection leaves the table before its socket closes: a file
// descriptor is never shut down after it was reused.
class Connections {
 public:
  using State = ConnectionSlots::State;
  Connections() : thread_([this] { loop(); }) {}
  ~Connections() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  // A new connection on `fd`: its id, or nullopt when it is to be refused.
  std::optional<int> admit(int fd) {
    std::lock_guard lock(mutex_);
    const int id = next_++;
    const ConnectionSlots::Admission a = slots_.admit(id, Clock::now());
    if (!a.admitted) return std::nullopt;
    if (a.closeFirst) closeLocked(*a.closeFirst);
    fds_[id] = fd;
    return id;
  }
  void set(int id, State state) {
    std::lock_guard lock(mutex_);
    slots_.set(id, state, Clock::now());
  }
  void release(int id) {
    std::lock_guard lock(mutex_);
    slots_.release(id);
    fds_.erase(id);
  }

 private:
  void closeLocked(int id) {
    const auto it = fds_.find(id);
    if (it == fds_.end()) return;
    ::shutdown(it->second, SHUT_RDWR);
    fds_.erase(it);
  }
  void loop() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, std::chrono::milliseconds(250));
      for (const int id : slots_.expired(Clock::now())) closeLocked(id);
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  ConnectionSlots slots_{kMaxConnections};
  std::map<int, int> fds_;  // connection id -> socket
  int next_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

// Takes a connection out of the table when its serving thread ends (before
// the socket, declared earlier, closes).
struct Leave {
  Connections& connections;
  int id;
  ~Leave() { connections.release(id); }
};

}  // namespace

struct Server::Impl {
  net::io_context io;
  tcp::acceptor acceptor{io};
  std::string host;
  std::string token;
  std::unique_ptr<Guard> guard;
  Handler handler;
  Log log;
  std::mutex handlerMutex;
  Connections connections;

  void serve(tcp::socket socket, int id);
  void serveWebSocket(tcp::socket socket, http::request<http::string_body> request);
  void say(const std::string& line) {
    if (log) log(line);
  }
};

Server::Server(const ServerOptions& options, Handler handler, Log log)
    : impl_(std::make_unique<Impl>()) {
  impl_->handler = std::move(handler);
  impl_->log = std::move(log);
  impl_->host = options.host;
  impl_->token = options.token;
  beast::error_code ec;
  const auto address = net::ip::make_address(options.host, ec);
  if (ec) throw Error("--host: " + options.host + " is not an IP address (" + ec.message() + ")");
  // Host and Origin must name the server (DNS rebinding), so it needs the one
  // address browsers will use for it; "any address" names none.
  if (address.is_unspecified())
    throw Error("--host: " + options.host +
                " listens on every address, but browsers must name one in Host; give the "
                "address other machines reach this one by (e.g. --host 192.168.1.20)");
  const tcp::endpoint endpoint(address, options.port);
  impl_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(endpoint, ec);
  if (!ec) impl_->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw Error(
        "cannot listen on " + options.host + ":" + std::to_string(options.port) + ": " +
            ec.message() +
            (ec == net::error::address_in_use ? " (choose another --port, or 0 for any)" : ""),
        Error::Kind::Runtime);
  // The names a browser may use for this server, for the Host and Origin checks.
  std::vector<std::string> hosts{options.host};
  if (address.is_loopback())
    for (const char* name : {"127.0.0.1", "localhost", "::1"})
      if (name != options.host) hosts.push_back(name);
  impl_->guard = std::make_unique<Guard>(options.token, hosts, port());
}

Server::~Server() = default;

std::uint16_t Server::port() const {
  return impl_->acceptor.local_endpoint().port();
}

std::string Server::url() const {
  const bool v6 = impl_->host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + impl_->host + "]" : impl_->host) + ":" + std::to_string(port()) +
         "/" + impl_->token + "/";
}

void Server::run() {
  for (;;) {
    tcp::socket socket(impl_->io);
    beast::error_code ec;
    impl_->acceptor.accept(socket, ec);
    if (ec) {
      impl_->say("accept failed: " + ec.message());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // e.g. out of descriptors
      continue;
    }
    const std::optional<int> id = impl_->connections.admit(socket.native_handle());
    if (!id) {
      // Every slot busy or a WebSocket: said at once, not by a timeout.
      impl_->say("refused a connection: " + std::to_string(kMaxConnections) +
                 " busy connections already open");
      constexpr std::string_view kBusy =
          "HTTP/1.1 503 Service Unavailable\r\nServer: locshade-paint\r\nRetry-After: 1\r\n"
          "Content-Type: text/plain; charset=utf-8\r\nContent-Length: 36\r\n"
          "Connection: close\r\n\r\nevery connection is busy; try again\n";
      net::write(socket, net::buffer(kBusy.data(), kBusy.size()), ec);
      continue;  // the socket closes here
    }
    std::thread([impl = impl_.get(), s = std::move(socket), id = *id]() mutable {
      impl->serve(std::move(s), id);
    }).detach();
  }
}

namespace {

http::response<http::string_body> plain(int status, const std::string& body, unsigned version) {
  http::response<http::string_body> res{static_cast<http::status>(status), version};
  res.set(http::field::server, "locshade-paint");
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.set(http::field::cache_control, "no-store");
  res.body() = body + "\n";
  res.keep_alive(false);
  res.prepare_payload();
  return res;
}

}  // namespace

void Server::Impl::serve(tcp::socket socket, int id) {
  const Leave leave{connections, id};
  try {
    beast::flat_buffer buffer;
    for (;;) {
      http::request_parser<http::string_body> parser;
      parser.header_limit(kMaxHeaderBytes);
      parser.body_limit(0);  // the protocol's requests carry no body (guard.h)
      beast::error_code ec;
      // Idle until the request's first byte (a keep-alive connection may
      // already hold it), then busy until answered.
      connections.set(id, ConnectionSlots::State::Idle);
      if (buffer.size() == 0) socket.wait(tcp::socket::wait_read, ec);
      if (ec) break;
      connections.set(id, ConnectionSlots::State::Busy);
      http::read(socket, buffer, parser, ec);
      const unsigned version = parser.is_header_done() ? parser.get().version() : 11;
      if (ec == http::error::end_of_stream) break;
      if (ec == http::error::header_limit) {
        http::write(socket, plain(431, "the request's headers are larger than 8 KiB", version), ec);
        break;
      }
      if (ec == http::error::body_limit) {
        http::write(socket, plain(413, "requests carry no body", version), ec);
        break;
      }
      if (ec) {
        if (ec != net::error::eof && ec != net::error::connection_reset &&
            ec != net::error::operation_aborted && ec != net::error::shut_down)
          http::write(socket, plain(400, "a malformed HTTP request: " + ec.message(), version), ec);
        break;
      }
      http::request<http::string_body> request = parser.release();
      Request r;
      const std::string method(request.method_string());
      const std::string target(request.target());
      const std::string hostHeader(request[http::field::host]);
      const std::string origin(request[http::field::origin]);
      r.method = method;
      r.target = target;
      r.host = hostHeader;
      r.origin = origin;
      r.upgrade = websocket::is_upgrade(request);
      r.bodyBytes = request.body().size();
      r.hostHeaders = request.count(http::field::host);
      r.originHeaders = request.count(http::field::origin);
      r.webSocketKeyHeaders = request.count(http::field::sec_websocket_key);
      const Verdict verdict = guard->check(r);
      if (verdict.status != 200) {
        say(quote(method) + " " + quote(target, 80) +
            " refused: " + std::to_string(verdict.status) + " " + verdict.reason);
        http::write(socket, plain(verdict.status, verdict.reason, request.version()), ec);
        break;
      }
      if (verdict.webSocket) {
        connections.set(id, ConnectionSlots::State::WebSocket);
        serveWebSocket(std::move(socket), std::move(request));
        return;
      }
      http::response<http::string_body> res{http::status::ok, request.version()};
      res.set(http::field::server, "locshade-paint");
      res.set(http::field::content_type, std::string(verdict.file->contentType));
      // The token is in every path: no caching, no referrer, no framing.
      res.set(http::field::cache_control, "no-store");
      res.set("Referrer-Policy", "no-referrer");
      res.set("X-Content-Type-Options", "nosniff");
      res.set("Content-Security-Policy",
              "default-src 'self'; connect-src 'self'; img-src 'self' data:; "
              "frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
      if (method != "HEAD") res.body() = std::string(verdict.file->body);
      res.keep_alive(request.keep_alive());
      res.prepare_payload();
      if (method == "HEAD") res.content_length(verdict.file->body.size());
      http::write(socket, res, ec);
      if (ec || !res.keep_alive()) break;
    }
    beast::error_code ignored;
    socket.shutdown(tcp::socket::shutdown_send, ignored);
  } catch (const std::exception& e) {
    say(std::string("a connection failed: ") + e.what());
  }
}

void Server::Impl::serveWebSocket(tcp::socket socket, http::request<http::string_body> request) {
  beast::error_code ec;
  // Replies are written as a few large messages: without TCP_NODELAY, Nagle's
  // algorithm holds each message's last segment until the page's delayed
  // ACK (~40 ms on Linux), which doubled a stroke's latency.
  socket.set_option(tcp::no_delay(true), ec);
  websocket::stream<tcp::socket> ws(std::move(socket));
  // A frame is one WebSocket frame, not 4 KiB pieces.
  ws.auto_fragment(false);
  // No permessage-deflate: at level 1 Beast takes ~9 ms to deflate a 2 MB
  // frame here, more than the raw frame takes to reach the page on loopback
  // (docs/performance.md, "Interactive speed").
  // Past this, Beast fails the connection with close code 1009 (too big).
  ws.read_message_max(kMaxMessageBytes);
  ws.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::server, "locshade-paint"); }));
  ws.accept(request, ec);
  if (ec) {
    say("a WebSocket handshake failed: " + ec.message());
    return;
  }
  for (;;) {
    beast::flat_buffer buffer;
    ws.read(buffer, ec);
    if (ec == websocket::error::closed || ec == net::error::eof ||
        ec == net::error::connection_reset)
      return;
    if (ec) {
      say("a WebSocket closed: " + ec.message());
      return;
    }
    std::vector<Outgoing> replies;
    if (!ws.got_text()) {
      replies.push_back({false, errorReply("",
                                           "binary messages are not part of the protocol "
                                           "(send JSON text)")});
    } else {
      const std::string message = beast::buffers_to_string(buffer.data());
      std::lock_guard lock(handlerMutex);
      replies = handler(message);
    }
    for (const Outgoing& reply : replies) {
      ws.text(!reply.binary);
      ws.binary(reply.binary);
      ws.write(net::buffer(reply.data), ec);
      if (ec) {
        say("a WebSocket write failed: " + ec.message());
        return;
      }
    }
  }
}

}  // namespace locshade::paint
