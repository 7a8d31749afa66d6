// `weave repl`: step a job by hand, inspect the machine, issue raw motions (libedit on a terminal, stdin otherwise).
#include <cmath>
#include <cstdio>
#include <string>
#include <cstdlib>
#include <memory>
#include <unistd.h>

#include <fmt/core.h>

#include "command.hpp"
#include "weave/hal/backends.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/diag/terminal.hpp"
#include "weave/runtime/load.hpp"
#include "weave/runtime/repl.hpp"

namespace weave::cli {

namespace {

struct ReplOptions : MachineOptions {
  std::string file;
};

int run_repl_command(const ReplOptions& o) {
  if (const std::string why = unused_option(o); !why.empty()) {
    fmt::print(stderr, "weave repl: {}\n", why);
    return bad_usage;
  }
  OpenedMachine opened = open_machine(o, o.file);
  auto& machine = opened.machine;
  std::optional<runtime::Job> job = std::move(opened.job);
  const bool terminal = ::isatty(STDIN_FILENO) && ::isatty(STDOUT_FILENO);
  const bool color = diag::colour_allowed(STDOUT_FILENO);  // not under TERM=dumb, NO_COLOR or off a terminal
  runtime::Repl repl(std::move(job), *machine, stdout, stderr, color);
  return runtime::run_repl(repl, terminal);
}

}  // namespace

void register_repl(Registry& r) {
  auto o = std::make_shared<ReplOptions>();
  CLI::App* app = r.add("repl", "Step a W-code job row by row at the machine (type `help` inside)",
                        [o] { return run_repl_command(*o); });
  app->add_option("FILE", o->file, "the W-code file (.wcode); optional for raw commands only")->type_name("FILE");
  add_machine_options(app, *o);
}

}  // namespace weave::cli
