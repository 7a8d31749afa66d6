// The HTTP side of `weave watch --serve`: what to answer (path checks, the index, the reload script); the
// HTTP itself is libweave-watch-http.so's (http_module.hpp), loaded on the first Server.
#include "weave/watch/server.hpp"

#include <algorithm>
#include <filesystem>
#include <utility>
#include <vector>

#include <dlfcn.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "weave/diag/diagnostics.hpp"
#include "weave/diag/read_input.hpp"
#include "http_module.hpp"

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
  nlohmann::json j{{"generation", s.generation}, {"ok", s.ok}, {"message", s.message}};
  if (!s.bug.empty()) j["bug"] = s.bug;  // only then: the data of a round without one is as before
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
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
    if (s.ok && !s.bug) { if (b) b.remove(); return; }
    if (!b) {
      b = document.createElement('pre');
      b.id = 'weave-watch-status';
      b.style.cssText = 'position:fixed;left:0;right:0;top:0;margin:0;z-index:1000;padding:6px 10px;' +
        'background:#7b241c;color:#fff;font:12px monospace;white-space:pre-wrap;max-height:40vh;overflow:auto';
      document.body.appendChild(b);
    }
    b.dataset.status = s.ok ? 'bug' : 'failed';
    b.textContent = s.ok ? 'weave watch: internal error (a bug in weave): the shape prediction failed; the other ' +
      'outputs are written and shown.\n' + s.bug + (s.message ? '\n' + s.message : '')
      : 'weave watch: the last compile failed; this page shows the last good outputs.\n' + s.message;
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

namespace {

std::string event_of(const Status& s) {
  return "event: compiled\ndata: " + status_json(s) + "\n\n";
}

// The module's entry point, loaded once: from next to the executable (the build folder), from
// the installed LIBDIR/weave, or from where this build put it.
http::StartFunction start_function() {
  static const auto loaded = []() -> std::pair<http::StartFunction, std::string> {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec).parent_path();
    const std::string candidates[] = {(exe / http::kModuleFile).string(),
                                      (exe / ".." / WEAVE_WATCH_HTTP_INSTALL_DIR / http::kModuleFile).string(),
                                      WEAVE_WATCH_HTTP_BUILD_FILE};
    std::string why;
    for (const std::string& file : candidates) {
      if (void* module = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE)) {
        if (void* start = dlsym(module, http::kStartSymbol)) return {reinterpret_cast<http::StartFunction>(start), ""};
        why = fmt::format("{} has no {}", file, http::kStartSymbol);
      } else if (why.empty() || fs::exists(file, ec)) {
        const char* error = dlerror();
        why = error ? error : file;
      }
    }
    return {nullptr, why};
  }();
  if (!loaded.first)
    throw diag::UserError(fmt::format("--serve: cannot load weave's HTTP server ({}): {}; reinstall weave",
                                      http::kModuleFile, loaded.second));
  return loaded.first;
}

}  // namespace

struct Server::Impl {
  std::string root;
  std::mutex mutex;
  Status status;
  std::unique_ptr<http::Listener> listener;

  int generation() {
    std::lock_guard lock(mutex);
    return status.generation;
  }

  // GET /: the pages in the folder, each a link.
  http::Reply index() {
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
    return {200, "text/html; charset=utf-8", inject_reload(html, generation())};
  }

  // GET /PATH: a file of the folder, as resolve_target says.
  http::Reply file(const std::string& target) {
    const Resolved r = resolve_target(root, target);
    const http::Reply missing{404, "text/plain; charset=utf-8", "404 not found\n"};
    if (r.status == 403) return {403, "text/plain; charset=utf-8", "403 forbidden: only files inside the served folder\n"};
    if (r.status != 200) return missing;
    std::string bytes;
    try {
      bytes = diag::read_input(r.file, diag::InputKind::wcode);
    } catch (const diag::UserError&) {
      return missing;  // replaced or removed between the check and the read
    }
    const std::string type = content_type(r.file);
    if (type.rfind("text/html", 0) == 0) bytes = inject_reload(bytes, generation());
    return {200, type, std::move(bytes)};
  }
};

Server::Server(std::string root, std::string host, int port) : impl_(std::make_unique<Impl>()), host_(std::move(host)) {
  impl_->root = std::move(root);
  Impl& s = *impl_;
  http::Start start;
  start.host = host_;
  start.port = port;
  start.event = event_of(s.status);
  start.index = [&s] { return s.index(); };
  start.file = [&s](const std::string& target) { return s.file(target); };
  s.listener.reset(start_function()(start));
  if (!s.listener)
    throw diag::UserError(fmt::format("--serve: cannot listen on {}:{}: {}; choose another port, or 0 for a free one",
                                      bracketed(host_), port, start.error));
  port_ = s.listener->port();
}

Server::~Server() = default;

std::string Server::url() const {
  return fmt::format("http://{}:{}/", bracketed(host_), port_);
}

void Server::announce(const Status& status) {
  std::lock_guard lock(impl_->mutex);  // the streams get the rounds in the order of their statuses
  impl_->status = status;
  impl_->listener->publish(event_of(status));
}

}  // namespace weave::watch
