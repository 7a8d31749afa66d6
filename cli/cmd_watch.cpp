// `weave watch`: compile a recipe, then again on every save of anything it reads; with --serve, serve the outputs to pages that reload themselves.
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/core.h>

#include "command.hpp"
#include "weave/diag/read_input.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/watch/folder_watch.hpp"
#include "weave/watch/incremental.hpp"
#include "weave/watch/server.hpp"

namespace weave::cli {

namespace {

struct WatchCliOptions {
  std::string recipe;
  lang::LoadOptions load;
  pipeline::CompileOptions compile;
  std::string serve;  // [ADDR:]PORT, "" = no server
  bool quiet = false;
};

struct Listen {
  std::string host = "127.0.0.1";
  int port = 0;
};

// [ADDR:]PORT, ADDR an IPv4 address, a name, or an IPv6 address in brackets.
std::optional<Listen> parse_listen(const std::string& spec) {
  Listen l;
  std::string port = spec;
  if (const std::size_t colon = spec.rfind(':'); colon != std::string::npos) {
    l.host = spec.substr(0, colon);
    port = spec.substr(colon + 1);
    if (l.host.size() >= 2 && l.host.front() == '[' && l.host.back() == ']') l.host = l.host.substr(1, l.host.size() - 2);
    if (l.host.empty()) return std::nullopt;
  }
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  l.port = std::stoi(port);
  if (l.port > 65535) return std::nullopt;
  return l;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// SIGINT and SIGTERM, blocked in every thread (the server's inherit the mask) and read
// from a signalfd by the loop, so that Ctrl-C ends it between rounds and unwinds cleanly.
int signal_fd() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  ::signal(SIGPIPE, SIG_IGN);  // a browser closing its stream is the server's business
  const int fd = ::signalfd(-1, &set, SFD_CLOEXEC);
  if (fd < 0) throw diag::InternalError("weave watch: signalfd failed");
  return fd;
}

void print_round(const WatchCliOptions& o, const watch::Round& r) {
  (o.quiet ? r.diagnostics.without_notes() : r.diagnostics).print(stderr);
  if (r.ok) {
    fmt::print("weave watch: round {}: compiled {}{} -> {}\n", r.generation,
               r.compiled.empty() ? "nothing" : joined(r.compiled),
               r.reused.empty() ? "" : fmt::format(" (kept {}: inputs unchanged)", joined(r.reused)),
               o.compile.output_dir);
  } else if (r.generation > 0) {
    fmt::print("weave watch: the compile failed; {} keeps the outputs of round {}\n", o.compile.output_dir, r.generation);
  } else {
    fmt::print("weave watch: the compile failed; nothing written yet\n");
  }
  // A bug in the shape prediction: the other outputs are written; the session goes on and ends with exit 3.
  if (!r.internal_error.empty()) fmt::print(stderr, "weave watch: internal error: {}\n", r.internal_error);
  std::fflush(stdout);
}

int run_watch(const WatchCliOptions& o) {
  std::optional<Listen> listen;
  if (!o.serve.empty()) {
    listen = parse_listen(o.serve);
    if (!listen) {
      fmt::print(stderr, "weave watch: --serve {}: expected [ADDR:]PORT with PORT 0..65535 (0: a free port), e.g. 8080 "
                 "or 0.0.0.0:8080\n", o.serve);
      return bad_usage;
    }
  }
  // A recipe that is not there at all is a mistake in the command, not an edit in progress.
  (void)diag::read_input(o.recipe, diag::InputKind::recipe);

  const int stop = signal_fd();
  watch::FolderWatch files;
  // The address is taken before the first compile, so that a port in use fails at once.
  std::unique_ptr<watch::Server> server;
  if (listen) {
    std::error_code ec;
    std::filesystem::create_directories(o.compile.output_dir, ec);
    if (ec) throw diag::UserError(fmt::format("{}: cannot create the folder: {}", o.compile.output_dir, ec.message()));
    server = std::make_unique<watch::Server>(o.compile.output_dir, listen->host, listen->port);
  }
  watch::IncrementalCompiler compiler(o.recipe, o.load, o.compile);
  watch::Round round = compiler.run();
  print_round(o, round);
  files.set_files(round.inputs);
  const auto status = [](const watch::Round& r) {
    return watch::Status{r.generation, r.ok, r.diagnostics.str(), r.internal_error};
  };
  bool bug = !round.internal_error.empty();
  if (server) {
    server->announce(status(round));
    fmt::print("weave watch: serving {} at {}\n", o.compile.output_dir, server->url());
  }
  fmt::print("weave watch: watching {}; Ctrl-C to stop\n", joined(round.inputs));
  std::fflush(stdout);

  for (;;) {
    const std::vector<std::string> changed = files.wait(stop);
    if (changed.empty()) break;  // SIGINT or SIGTERM
    if (!o.quiet) fmt::print("weave watch: changed: {}\n", joined(changed));
    round = compiler.run();
    print_round(o, round);
    files.set_files(round.inputs);
    if (server) server->announce(status(round));
    bug = bug || !round.internal_error.empty();
  }
  ::close(stop);
  fmt::print("weave watch: stopped{}\n", bug ? "; the shape prediction met an internal error (above): exit 3" : "");
  return bug ? internal : ok;
}

}  // namespace

void register_watch(Registry& r) {
  auto o = std::make_shared<WatchCliOptions>();
  CLI::App* app = r.add("watch",
                        "Compile a .weave recipe as `weave compile` does, then again on every save of the recipe or of anything "
                        "it reads (imports, meshes, charts), compiling only the pieces whose inputs changed; a failed compile "
                        "keeps the last good outputs. With --serve, serve DIR over HTTP: its pages reload themselves after "
                        "each good compile. Ctrl-C ends it (docs/watch.md)",
                        [o] { return run_watch(*o); });
  app->add_option("RECIPE", o->recipe, "the recipe (.weave)")->required();
  app->add_option("-o,--output", o->compile.output_dir, "folder for the outputs (created when missing)")
      ->capture_default_str();
  app->add_option("--serve", o->serve,
                  "serve DIR over HTTP on [ADDR:]PORT (ADDR default 127.0.0.1; PORT 0: a free one, the URL is printed)")
      ->type_name("[ADDR:]PORT");
  app->add_option("--stdlib", o->load.stdlib_dir, "folder of the standard library modules (as for weave compile)");
  app->add_flag("--predict,!--no-predict", o->compile.predict,
                "also predict the fabric on its form, as weave compile does by default; off here so that a save stays "
                "quick (a second or more a piece on top of the compile; docs/watch.md)");
  app->add_flag("-q,--quiet", o->quiet, "print only errors and warnings and the round lines: no notes");
}

}  // namespace weave::cli
