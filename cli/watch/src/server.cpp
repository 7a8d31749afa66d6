// The HTTP side of `weave watch --serve`: a table of routes over cpp-httplib; path checks and the reload script.
#include "weave/watch/server.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fmt/core.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "weave/diag/diagnostics.hpp"
#include "weave/diag/read_input.hpp"

namespace weave::watch {

namespace fs = std::filesystem;

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool inside(const fs::path& root, const fs::path& p) {
  const auto r = root.native(), s = p.native();
  return s == r || (s.size() > r.size() && s.compare(0, r.size(), r) == 0 && (r.back() == '/' || s[r.size()] == '/'));
}

std::string content_type(const fs::path& file) {
  static const std::pair<const char*, const char*> kTypes[] = {
      {".html", "text/html; charset=utf-8"}, {".json", "application/json"}, {".png", "image/png"},
      {".js", "text/javascript"},            {".css", "text/css"},          {".svg", "image/svg+xml"},
      {".wcode", "text/plain; charset=utf-8"}, {".knit", "text/plain; charset=utf-8"},
      {".wif", "text/plain; charset=utf-8"},   {".txt", "text/plain; charset=utf-8"}};
  const std::string ext = file.extension().string();
  for (const auto& [e, type] : kTypes)
    if (ext == e) return type;
  return "application/octet-stream";
}

std::string status_json(const Status& s) {
  return nlohmann::json{{"generation", s.generation}, {"ok", s.ok}, {"message", s.message}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The page's side of the reload: one EventSource; `compiled` events newer than the page
// reload it, failed ones show what failed above the last good page.
constexpr const char* kReloadScript = R"(<script id="weave-watch-reload">(() => {
  const loaded = %GENERATION%;
  const events = new EventSource('/events');
  events.addEventListener('compiled', (e) => {
    const s = JSON.parse(e.data);
    if (s.ok && s.generation > loaded) { location.reload(); return; }
    let b = document.getElementById('weave-watch-status');
    if (s.ok) { if (b) b.remove(); return; }
    if (!b) {
      b = document.createElement('pre');
      b.id = 'weave-watch-status';
      b.style.cssText = 'position:fixed;left:0;right:0;top:0;margin:0;z-index:1000;padding:6px 10px;' +
        'background:#7b241c;color:#fff;font:12px monospace;white-space:pre-wrap;max-height:40vh;overflow:auto';
      document.body.appendChild(b);
    }
    b.dataset.status = 'failed';
    b.textContent = 'weave watch: the last compile failed; this page shows the last good outputs.\n' + s.message;
  });
})();</script>
)";

// An IPv6 address in brackets, as URLs write it.
std::string bracketed(const std::string& host) {
  return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

}  // namespace

Resolved resolve_target(const std::string& root, const std::string& target) {
  const Resolved forbidden{403, ""}, missing{404, ""};
  std::string raw = target.substr(0, target.find_first_of("?#"));
  if (raw.empty() || raw[0] != '/') return forbidden;
  std::string path;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    char c = raw[k];
    if (c == '%') {
      const int hi = k + 2 < raw.size() ? hex_digit(raw[k + 1]) : -1, lo = hi >= 0 ? hex_digit(raw[k + 2]) : -1;
      if (lo < 0) return forbidden;
      c = static_cast<char>(hi * 16 + lo);
      if (c == '/' || c == '\\') return forbidden;
      k += 2;
    } else if (c == '\\') {
      return forbidden;
    }
    if (c == '\0') return forbidden;
    path += c;
  }
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return missing;
  fs::path joined = base;
  std::vector<std::string> segments;
  for (std::size_t at = 1; at <= path.size();) {
    const std::size_t end = std::min(path.find('/', at), path.size());
    segments.push_back(path.substr(at, end - at));
    at = end + 1;
  }
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const std::string& s = segments[k];
    if (s.empty() && k + 1 == segments.size()) break;  // a trailing slash
    if (s.empty() || s == "." || s == "..") return forbidden;
    if (s[0] == '.') return missing;  // dot files: the writer's temporaries, locks
    joined /= s;
  }
  if (joined == base) return missing;  // the folder itself: GET / lists the pages
  const fs::path real = fs::canonical(joined, ec);
  if (ec) {
    // Not there, or a dangling link: a link pointing out of root is refused either way.
    const fs::path lexical = fs::weakly_canonical(joined, ec);
    return !ec && !inside(base, lexical) ? forbidden : missing;
  }
  if (!inside(base, real)) return forbidden;
  if (!fs::is_regular_file(real, ec)) return missing;
  return {200, real.string()};
}

std::string inject_reload(const std::string& html, int generation) {
  std::string script = kReloadScript;
  const std::string key = "%GENERATION%";
  script.replace(script.find(key), key.size(), std::to_string(generation));
  std::string out = html;
  // The page loads nothing (its policy is default-src 'none'): as served, it may also open
  // the event stream of the server it came from.
  const std::string policy = "http-equiv=\"Content-Security-Policy\" content=\"";
  if (const std::size_t at = out.find(policy); at != std::string::npos)
    out.insert(at + policy.size(), "connect-src 'self'; ");
  const std::size_t body = out.rfind("</body>");
  out.insert(body == std::string::npos ? out.size() : body, script);
  return out;
}

struct Server::Impl {
  std::string root;
  httplib::Server http;
  std::mutex mutex;
  std::condition_variable changed;
  Status status;
  int announcements = 0;  // announce() calls so far: each stream sends every one it has not sent
  bool stopping = false;
  std::atomic<bool> listened{false};  // listen_after_bind() returned

  Status current() {
    std::lock_guard lock(mutex);
    return status;
  }

  // GET /events: the current status at once, then one event per round. A comment every 2 s
  // keeps proxies from closing an idle stream and finds a stream whose page has gone (its
  // write fails), so that it does not hold one of the server's threads for long. Ends when
  // the server stops.
  void events(const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider("text/event-stream", [this, sent = -1](std::size_t, httplib::DataSink& sink) mutable {
      std::unique_lock lock(mutex);
      const auto fresh = [&] { return stopping || announcements != sent; };
      if (!changed.wait_for(lock, std::chrono::seconds(2), fresh)) {
        lock.unlock();
        return sink.write(": idle\n\n", 8);
      }
      if (stopping) return false;
      sent = announcements;
      const std::string event = "event: compiled\ndata: " + status_json(status) + "\n\n";
      lock.unlock();
      return sink.write(event.data(), event.size());
    });
  }

  // GET /: the pages in the folder, each a link.
  void index(const httplib::Request&, httplib::Response& res) {
    std::vector<std::string> pages;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(root, ec))
      if (e.path().extension() == ".html" && e.path().filename().string()[0] != '.') pages.push_back(e.path().filename());
    std::sort(pages.begin(), pages.end());
    std::string html = "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>weave watch</title></head><body>\n"
                       "<h1>weave watch</h1>\n<ul>\n";
    for (const auto& p : pages) {
      std::string escaped;
      for (const char c : p) escaped += c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '"' ? "&quot;" : std::string(1, c);
      html += fmt::format("<li><a href=\"/{0}\">{0}</a></li>\n", escaped);
    }
    html += "</ul>\n</body></html>\n";
    res.set_header("Cache-Control", "no-store");
    res.set_content(inject_reload(html, current().generation), "text/html; charset=utf-8");
  }

  void file(const httplib::Request& req, httplib::Response& res) {
    const Resolved r = resolve_target(root, req.target);
    if (r.status != 200) {
      res.status = r.status;
      res.set_content(r.status == 403 ? "403 forbidden: only files inside the served folder\n" : "404 not found\n",
                      "text/plain; charset=utf-8");
      return;
    }
    std::string bytes;
    try {
      bytes = diag::read_input(r.file, diag::InputKind::wcode);
    } catch (const diag::UserError&) {
      res.status = 404;  // replaced or removed between the check and the read
      res.set_content("404 not found\n", "text/plain; charset=utf-8");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    const std::string type = content_type(r.file);
    if (type.rfind("text/html", 0) == 0) bytes = inject_reload(bytes, current().generation);
    res.set_content(std::move(bytes), type);
  }
};

Server::Server(std::string root, std::string host, int port) : impl_(std::make_unique<Impl>()), host_(std::move(host)) {
  impl_->root = std::move(root);
  Impl& s = *impl_;
  httplib::Server& http = s.http;
  http.new_task_queue = [] { return new httplib::ThreadPool(16); };
  http.set_keep_alive_timeout(1);
  struct Route {
    const char* pattern;
    void (Impl::*handler)(const httplib::Request&, httplib::Response&);
  };
  // The routes, in the order they are matched.
  static const Route kRoutes[] = {{"/events", &Impl::events}, {"/", &Impl::index}, {"/.*", &Impl::file}};
  for (const Route& r : kRoutes)
    http.Get(r.pattern, [&s, h = r.handler](const httplib::Request& req, httplib::Response& res) { (s.*h)(req, res); });
  const std::string where = fmt::format("{}:{}", bracketed(host_), port);
  errno = 0;
  port_ = port == 0 ? http.bind_to_any_port(host_) : (http.bind_to_port(host_, port) ? port : -1);
  if (port_ <= 0)
    throw diag::UserError(fmt::format("--serve: cannot listen on {}: {}; choose another port, or 0 for a free one",
                                      where, errno ? std::strerror(errno) : "the address is in use or not this machine's"));
  thread_ = std::thread([&s] {
    s.http.listen_after_bind();
    s.listened = true;
  });
}

Server::~Server() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->changed.notify_all();
  // stop() does nothing to a server that has not started listening yet: wait until it has
  // (or has given up) so that the thread cannot start listening after the stop.
  while (!impl_->http.is_running() && !impl_->listened) std::this_thread::yield();
  impl_->http.stop();
  if (thread_.joinable()) thread_.join();
}

std::string Server::url() const {
  return fmt::format("http://{}:{}/", bracketed(host_), port_);
}

void Server::announce(const Status& status) {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->status = status;
    ++impl_->announcements;
  }
  impl_->changed.notify_all();
}

}  // namespace weave::watch
