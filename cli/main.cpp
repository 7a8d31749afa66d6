// The `weave` executable: parses the command line and runs one subcommand; all work lives in the libraries.
#include <malloc.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include <fmt/core.h>

#include "command.hpp"
#include "generate_docs.hpp"
#include "version.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/hal/backends.hpp"
#include "weave/runtime/load.hpp"

namespace weave::cli {

CLI::App* Registry::add(const std::string& name, const std::string& description, Action action) {
  CLI::App* sub = app_.add_subcommand(name, description);
  commands_.emplace_back(sub, std::move(action));
  return sub;
}

const Action* Registry::selected() const {
  for (const auto& [app, action] : commands_)
    if (app->parsed()) return &action;
  return nullptr;
}

std::string& program_path() {
  static std::string path = "weave";
  return path;
}

std::string shell_quote(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                             "0123456789_-+=.,/:@%^") == std::string::npos;
  if (plain) return word;
  std::string q = "'";
  for (const char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

CLI::Validator speed_validator() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        double x = -1;
        std::size_t used = 0;
        try {
          x = std::stod(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != v.size() || !(x == 0 || (x >= kMinSpeed && x <= kMaxSpeed)))
          return fmt::format("must be 0 (as fast as possible) or from {} to {} (X times faster than the real "
                             "machine), got `{}`",
                             diag::number(kMinSpeed), diag::number(kMaxSpeed), v);
        return "";
      },
      fmt::format("0 or {}..{}", diag::number(kMinSpeed), diag::number(kMaxSpeed)));
}

void add_machine_options(CLI::App* app, MachineOptions& m) {
  m.app = app;
  std::string names;
  for (const auto& b : hal::backends())
    if (b.listed) names += fmt::format("{}{}", names.empty() ? "" : ", ", b.name);
  app->add_option("--backend", m.backend, fmt::format("machine backend: {} (default sim)", names))
      ->type_name("NAME")
      ->check(CLI::Validator(
          [names](std::string& v) -> std::string {
            for (const auto& b : hal::backends())
              if (b.listed && b.name == v) return "";
            return fmt::format("unknown backend `{}`; the backends are {}", v, names);
          },
          "NAME"));
  app->add_option("--profile", m.profile, "machine profile JSON (default: the paper's prototype)")->type_name("FILE");
  app->add_option("--speed", m.speed, "sim, gpio virtual chip: play X times faster than the real machine, 0.001..1000000 (default 0: instantly)")
      ->check(speed_validator())
      ->type_name("X");
  app->add_option("--machine-warps", m.machine_warps,
                  "the machine's width in warps, 1..1000000 (wins over everything; default: --profile's `warps`, else the backend's own width (gpio, mcu), else the file's @machine warps=N, else 100); a job narrower than the machine runs with the other warps held")
      ->check(CLI::Range(1, 1'000'000))
      ->type_name("N");
  app->add_option("--state", m.state, "simulator: keep the machine's physical state in this file")->type_name("FILE");
  app->add_option("--device", m.device,
                  "mcu: unix:PATH (weave mcu-emulator's socket) or /dev/ttyXXX; gpio: the GPIO chip (gpiochip0) or "
                  "virtual:TRACE.vcd (virtual chip, VCD trace)")
      ->type_name("DEV");
  app->add_option("--baud", m.baud, "mcu: serial rate of a /dev/tty device (default 115200)")
      ->check(CLI::Range(50, 10'000'000))
      ->type_name("N");
  app->add_option("--pins", m.pins, "gpio: the rig's pin map (JSON, docs/gpio.md; default: the documented wiring)")
      ->type_name("PINS.json");
}

std::string unused_option(const MachineOptions& m) {
  if (!m.app) return "";
  const std::string& b = m.backend;
  const bool socket = m.device.rfind("unix:", 0) == 0;
  const bool virtual_chip = m.device.rfind("virtual:", 0) == 0;
  struct Rule {
    const char* flag;
    bool unused;
    const char* why;
  };
  const Rule rules[] = {
      {"--speed", b == "mcu", "the machine sets its own pace (for the emulator: `weave mcu-emulator --speed X`)"},
      {"--speed", b == "gpio" && !virtual_chip && !m.device.empty(),
       "a GPIO chip moves at its pin map's step rates; --speed is for the simulator and the virtual chip"},
      {"--state", b == "mcu", "the MCU keeps the machine's state itself; --state is the simulator's"},
      {"--state", b == "gpio", "the GPIO bench rig keeps no state between runs; --state is the simulator's"},
      {"--device", b == "sim", "the simulator drives no device; --device is for --backend mcu or gpio"},
      {"--baud", b != "mcu", "it is the serial rate of --backend mcu --device /dev/ttyXXX"},
      {"--baud", b == "mcu" && socket, "a unix: socket has no serial rate; --baud is for --device /dev/ttyXXX"},
      {"--pins", b != "gpio", "it is the GPIO rig's pin map (--backend gpio)"},
  };
  for (const Rule& r : rules)
    if (r.unused && m.app->count(r.flag) > 0)
      return fmt::format("{} is not used by --backend {}: {}; leave it out", r.flag, b, r.why);
  return "";
}

OpenedMachine open_machine(const MachineOptions& m, const std::string& file, const std::function<void()>& before_open) {
  OpenedMachine out;
  if (!m.state.empty()) diag::check_output_path(m.state);  // rewritten on every motion: judged first
  out.profile = m.profile.empty() ? hal::Profile::prototype() : hal::Profile::load(m.profile);
  runtime::MachineChoice choice;
  if (m.machine_warps > 0) choice.warps = m.machine_warps;
  else if (m.profile.empty() && hal::default_warps(m.backend) > 0) {
    choice.warps = hal::default_warps(m.backend);
    choice.source = fmt::format("the `{}` backend's own width", m.backend);
  }
  choice.profile_fixed = !m.profile.empty();
  if (!file.empty())
    out.job = runtime::load_job_for_machine(file, out.profile, choice);
  else if (choice.warps)
    out.profile.warps = *choice.warps;
  if (before_open) before_open();
  // One run per machine state at a time, for the whole run.
  if (!m.state.empty()) out.state_lock = std::make_unique<diag::FileLock>(m.state, "machine state file");
  hal::BackendOptions bo;
  bo.speed = m.speed;
  bo.state_path = m.state;
  bo.device = m.device;
  bo.baud = m.baud;
  bo.pins = m.pins;
  out.machine = hal::open_backend(m.backend, out.profile, bo);
  return out;
}

}  // namespace weave::cli

namespace {

int run_main(int argc, char** argv);

/// --version: the project's version, and the checkout's `git describe` when built from one.
std::string version_text() {
  const std::string git = WEAVE_GIT_DESCRIBE;
  return std::string("weave ") + WEAVE_VERSION + (git.empty() ? "" : " (git " + git + ")");
}

/// The build-time modes cli/CMakeLists.txt runs: `--generate-man DIR` writes weave.1 and one page
/// per subcommand, `--generate-completion FILE` the bash completion, both from `app`'s tables.
/// Returns -1 when `argv` asks for neither.
int generate_docs(const CLI::App& app, int argc, char** argv) {
  if (argc != 3) return -1;
  const std::string mode = argv[1], target = argv[2];
  if (mode != "--generate-man" && mode != "--generate-completion") return -1;
  try {
    if (mode == "--generate-completion") {
      weave::diag::write_file_atomic(target, weave::cli::bash_completion(app));
    } else {
      std::filesystem::create_directories(target);
      for (const auto& [name, text] : weave::cli::man_pages(app, WEAVE_VERSION))
        weave::diag::write_file_atomic((std::filesystem::path(target) / name).string(), text);
    }
  } catch (const weave::diag::UserError& e) {
    e.diagnostics().print(stderr);
    return weave::cli::bad_input;
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "weave: {}\n", e.what());
    return weave::cli::bad_input;
  }
  return weave::cli::ok;
}

}  // namespace

// Output that could not be written is an error, whatever the command: stdout is flushed and
// checked here, in one place, for every exit path (`weave check X > /dev/full` exits 1).
int main(int argc, char** argv) {
  // Freed memory is kept for reuse rather than handed back to the system and faulted in again
  // (the compile's passes allocate and free arrays of like sizes one after another). Measured
  // on `weave compile` (alternating runs): up to 22 % fewer page faults, 0-4 % less wall time
  // on the Table 1 rows and 9 % at a million faces; peak memory +1..6 MB, -2 MB at a million.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 16 << 20);
  const int code = run_main(argc, argv);
  errno = 0;
  std::cout.flush();  // CLI11's help goes through std::cout (synced with stdout: this flushes it)
  int err = errno;
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  if (!err) err = errno;
  if (!flushed || std::ferror(stdout) || !std::cout.good()) {
    std::fprintf(stderr, "weave: cannot write to standard output: %s\n",
                 err ? std::strerror(err) : "an earlier write failed");
    return code == weave::cli::ok ? weave::cli::bad_input : code;
  }
  return code;
}

namespace {

int run_main(int argc, char** argv) {
  using namespace weave;
  CLI::App app{"weave: compile 3D surfaces into W-code and run it on a weaving machine"};
  if (argc > 0 && argv[0] && *argv[0]) cli::program_path() = argv[0];
  app.set_version_flag("--version", version_text());
  app.require_subcommand(1);
  cli::Registry registry(app);
  cli::register_knit2wcode(registry);
  cli::register_check(registry);
  cli::register_compile(registry);
  cli::register_run(registry);
  cli::register_repl(registry);
  cli::register_mcu_emulator(registry);
  cli::register_export(registry);
  cli::register_fmt(registry);
  cli::register_predict(registry);
  cli::register_watch(registry);
  cli::register_lsp(registry);
  if (const int code = generate_docs(app, argc, argv); code >= 0) return code;

  // The top level has only flags (--help, --version), so its first other word names the subcommand.
  // CLI11 would report an unknown one as "A subcommand is required"; name it instead.
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
  if (argc <= 1) {
    fmt::print(stderr, "weave: a command is required; commands: {} (see weave --help)\n", names);
    return cli::bad_usage;
  }
  for (int k = 1; k < argc; ++k) {
    const std::string word = argv[k];
    if (word.empty() || word[0] == '-') continue;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->check_name(word);
    if (known) break;
    fmt::print(stderr, "weave: unknown command `{}`; commands: {} (see weave --help)\n", word, names);
    return cli::bad_usage;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return cli::bad_usage;
  }

  const cli::Action* action = registry.selected();
  if (!action) {
    std::fputs(app.help().c_str(), stderr);
    return cli::bad_usage;
  }
  try {
    return (*action)();
  } catch (const diag::UserError& e) {
    e.diagnostics().print(stderr);
    return cli::bad_input;
  } catch (const diag::InternalError& e) {
    fmt::print(stderr, "weave: {}\n", e.what());
    return cli::internal;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "weave: internal error: out of memory\n");
    return cli::internal;
  } catch (const std::exception& e) {
    fmt::print(stderr, "weave: internal error (a bug in weave, please report it): {}\n", e.what());
    return cli::internal;
  }
}

}  // namespace
