// The boundary between `weave watch --serve` and cpp-httplib. Debian's libcpp-httplib is built with
// OpenSSL and initialises it when it is loaded (2.5M instructions, and libssl, libcrypto, brotli mapped),
// so it lives in a module of its own (libweave-watch-http.so) that only --serve loads: no other command
// pays for it. The module knows HTTP only; what to answer comes from weave's side (server.cpp).
#pragma once

#include <functional>
#include <string>

namespace weave::watch::http {

/// An answer to a GET (or HEAD) of a target.
struct Reply {
  int status = 404;
  std::string type;  ///< the Content-Type
  std::string body;
};

/// A listening server: its threads answer GET /events from publish()ed events, GET / with
/// Start::index and every other GET with Start::file. Destroying it stops it.
class Listener {
public:
  virtual ~Listener() = default;
  virtual int port() const = 0;
  /// Sends `event` (a whole server-sent event, blank line included) to every open /events stream
  /// and, on connect, to the streams opened from now on.
  virtual void publish(std::string event) = 0;
};

/// What the module's entry point needs.
struct Start {
  std::string host;
  int port = 0;        ///< 0: a free one
  std::string event;   ///< the first event of every stream until publish()
  std::function<Reply()> index;                         ///< GET /; called from the server's threads
  std::function<Reply(const std::string& target)> file;  ///< GET /PATH (the request target as sent); ditto
  std::string error;   ///< set when the entry point returns nullptr (cannot listen)
  int error_number = 0;  ///< errno of the failed bind (0: none known)
};

/// The module's entry point: a listening server, or nullptr with start.error set.
using StartFunction = Listener* (*)(Start& start);
inline constexpr const char* kStartSymbol = "weave_watch_http_start";
inline constexpr const char* kModuleFile = "libweave-watch-http.so";

}  // namespace weave::watch::http
