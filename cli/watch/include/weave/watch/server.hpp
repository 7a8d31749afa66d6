// Serving the output folder over HTTP (cpp-httplib): its files only, a server-sent events stream of the rounds, pages that reload themselves.
#pragma once

#include <memory>
#include <string>

namespace weave::watch {

/// What the server announces after each round (the `compiled` event's JSON data).
struct Status {
  int generation = 0;   ///< rounds that wrote outputs; a page loaded at an older one reloads
  bool ok = false;      ///< false: the last round failed and the folder holds older outputs
  std::string message;  ///< the round's diagnostics as printed ("" when none)
  std::string bug;      ///< the shape prediction's internal errors (Round::internal_error; "" when none)
};

/// The file a request target names inside `root`, or why not. `status` is 200 with `file`
/// set, 403 for a target that tries to leave or hide its path (`..` or `.` segments, an
/// encoded `/` or `\` (%2f, %2F, %5c, %5C), a raw `\`, a NUL, an empty segment such as a
/// leading `//`, a target that is not a path (absolute form `http://...`), a bad `%` escape,
/// or a symlink whose target lies outside `root`), 404 for a file that is not there (a
/// folder, a dot file). The query and fragment are ignored. `root` must exist.
struct Resolved {
  int status = 404;
  std::string file;  ///< canonical path, inside root's canonical path
};
Resolved resolve_target(const std::string& root, const std::string& target);

/// `html` with the reload script put before its last `</body>` (or at its end): it listens
/// to /events, reloads the page when a round newer than `generation` wrote the outputs, and
/// shows a banner while the last round failed. A Content-Security-Policy meta tag (the
/// piece's page has `default-src 'none'`) gets `connect-src 'self'` so that the script may
/// open the stream. The file on disk is not changed.
std::string inject_reload(const std::string& html, int generation);

/// Serves `root` on host:port (port 0: a free one) from threads of its own, until destroyed. The first
/// Server loads libweave-watch-http.so (cpp-httplib, and with it OpenSSL), which no other command loads.
/// Routes: GET /events (text/event-stream: a `compiled` event with the Status on connect and
/// after every announce()), GET / (links to the pages), GET /PATH (a file of root, as
/// resolve_target says; .html pages with inject_reload). Nothing but GET and HEAD.
class Server {
public:
  /// Throws UserError when it cannot listen ("cannot listen on HOST:PORT: ...") or load the module.
  Server(std::string root, std::string host, int port);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const { return port_; }
  /// http://HOST:PORT/ (an IPv6 host in brackets).
  std::string url() const;
  /// Publishes a round's status to every open /events stream and to pages served from now on.
  void announce(const Status& status);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string host_;
  int port_ = 0;
};

}  // namespace weave::watch
