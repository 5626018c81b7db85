#pragma once
// locshade-paint's HTTP and WebSocket server (Boost.Beast, kept inside
// server.cpp): the page's fixed files and the protocol socket, behind
// paint::Guard's checks. One thread per connection, blocking I/O; requests
// to the handler are serialised (the session is not shared between threads).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "paint/protocol.h"

namespace locshade::paint {

struct ServerOptions {
  std::string host = "127.0.0.1";  // the address to listen on (--host)
  std::uint16_t port = 0;          // 0: any free port
  std::string token;
};

class Server {
 public:
  using Handler = std::function<std::vector<Outgoing>(std::string_view message)>;
  using Log = std::function<void(const std::string& line)>;
  // Binds and listens (throws locshade::Error when the address is taken).
  Server(const ServerOptions& options, Handler handler, Log log);
  ~Server();
  // The port bound (options.port, or the one the system chose).
  std::uint16_t port() const;
  // "http://127.0.0.1:PORT/TOKEN/".
  std::string url() const;
  // Serves until the process ends; a bad request or connection never stops it.
  void run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace locshade::paint
