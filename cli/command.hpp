// The CLI's subcommand registry: each subcommand lives in its own cmd_*.cpp and registers itself here.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "weave/diag/atomic_file.hpp"
#include "weave/hal/machine.hpp"
#include "weave/hal/profile.hpp"
#include "weave/runtime/plan.hpp"

namespace weave::cli {

/// Exit codes of every subcommand.
enum Exit : int { ok = 0, bad_input = 1, bad_usage = 2, internal = 3 };

/// The program as it was invoked (argv[0]), so that a printed command can be typed as is.
std::string& program_path();

/// `word` quoted for a POSIX shell when it needs to be (`it's` -> `'it'\''s'`).
std::string shell_quote(const std::string& word);

/// What a subcommand runs once its arguments are parsed; returns an exit code.
/// It may throw diag::UserError (printed, exit 1) or diag::InternalError (exit 3).
using Action = std::function<int()>;

class Registry {
public:
  explicit Registry(CLI::App& app) : app_(app) {}
  /// Adds subcommand `name`; the caller binds options on the returned app.
  CLI::App* add(const std::string& name, const std::string& description, Action action);
  /// The action of the subcommand that was parsed, or nullptr.
  const Action* selected() const;

private:
  CLI::App& app_;
  std::vector<std::pair<CLI::App*, Action>> commands_;
};

/// The machine options `run` and `repl` share: which backend, its profile and width, the
/// simulator's pace and its state file.
struct MachineOptions {
  std::string backend = "sim";
  std::string profile;
  double speed = 0;        ///< 0: instantly; else X times faster than the real machine
  int machine_warps = 0;   ///< 0: the file's @machine warps=N, else --profile's, else 100
  std::string state;
  std::string device;      ///< mcu: unix:PATH or /dev/ttyXXX; gpio: gpiochip0 or virtual:TRACE.vcd
  int baud = 115200;       ///< mcu: serial rate
  std::string pins;        ///< gpio: pin map JSON
  const CLI::App* app = nullptr;  ///< the subcommand the options were parsed by (which were given)
};

/// Why an option given on the command line is not used by the chosen backend (`--speed` on
/// `mcu`, `--device` on `sim`, ...), or "" when every one is. The caller exits 2 with it.
std::string unused_option(const MachineOptions& m);

/// --speed X: 0 (as fast as possible) or kMinSpeed..kMaxSpeed times the real machine; the
/// message names the range. Shared by run, repl and mcu-emulator.
inline constexpr double kMinSpeed = 1e-3;
inline constexpr double kMaxSpeed = 1e6;
CLI::Validator speed_validator();

/// Adds --backend, --profile, --speed, --machine-warps, --state, --device and --pins bound to `m`.
void add_machine_options(CLI::App* app, MachineOptions& m);

/// What `run` and `repl` drive: the machine model, the job (when a file is given), the lock
/// on the state file and the backend.
struct OpenedMachine {
  hal::Profile profile;
  std::optional<runtime::Job> job;
  std::unique_ptr<diag::FileLock> state_lock;
  std::unique_ptr<hal::Machine> machine;
};

/// profile (--profile, else the prototype) -> the job read and checked for that machine
/// (`file`, may be empty) -> `before_open` (e.g. the journal's lock) -> the state file's
/// lock -> hal::open_backend. Everything about the file is checked before the machine is
/// opened. Throws diag::UserError.
OpenedMachine open_machine(const MachineOptions& m, const std::string& file,
                           const std::function<void()>& before_open = {});

// One registration function per subcommand file.
void register_knit2wcode(Registry& r);
void register_check(Registry& r);
void register_compile(Registry& r);
void register_run(Registry& r);
void register_repl(Registry& r);
void register_mcu_emulator(Registry& r);
void register_export(Registry& r);
void register_fmt(Registry& r);
void register_predict(Registry& r);
void register_watch(Registry& r);
void register_lsp(Registry& r);

}  // namespace weave::cli
