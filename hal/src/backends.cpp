// The backend registry, the one place machines are made: the simulator (and its in-memory replay), the MCU link and the GPIO rig.
#include "weave/hal/backends.hpp"

#include <fmt/core.h>

#include "weave/hal/mcu.hpp"
#include "weave/hal/sim.hpp"
#include "weave/diag/diagnostics.hpp"
#ifdef WEAVE_WITH_GPIO
#include "weave/hal/gpio/rig.hpp"
#endif

namespace weave::hal {

void Machine::restore(const MachineState&) {
  throw diag::UserError(fmt::format("the `{}` backend cannot have its state set; use the simulator", backend_name()));
}

void Machine::adopt_counts(const MachineState&) {
  throw diag::UserError(fmt::format("the `{}` backend cannot take over a job's counts after a reset", backend_name()));
}

const std::vector<BackendInfo>& backends() {
  static const std::vector<BackendInfo> list{
      {"sim", "simulator: full state model, timing and thread accounting (dry run)", true},
      {"mcu", "framed serial link to the machine's MCU (--device unix:PATH|/dev/ttyXXX)", true},
#ifdef WEAVE_WITH_GPIO
      {"gpio", "libgpiod bench rig (--device gpiochipN or virtual:TRACE.vcd)", true, true, 16},
#else
      {"gpio", "libgpiod bench rig (configure with -DWEAVE_WITH_GPIO=ON)", false},
#endif
      {"replay", "in-memory instant simulator for dry runs and the REPL's goto (never persisted)", true, false},
  };
  return list;
}

int default_warps(std::string_view name) {
  for (const auto& b : backends())
    if (b.name == name) return b.default_warps;
  return 0;
}

std::unique_ptr<Machine> open_backend(std::string_view name, const Profile& profile, const BackendOptions& options) {
  for (const auto& b : backends()) {
    if (b.name != name) continue;
    if (name == "sim") return std::make_unique<SimMachine>(profile, options.speed, options.state_path);
    if (name == "mcu") {
      if (options.device.empty())
        throw diag::UserError("backend `mcu` needs --device unix:PATH (from `weave mcu-emulator --socket PATH`) or "
                              "--device /dev/ttyXXX (the machine's serial port)");
      return std::make_unique<McuMachine>(profile, options.device, options.baud);
    }
    if (name == "replay") return std::make_unique<SimMachine>(profile);
#ifdef WEAVE_WITH_GPIO
    if (name == "gpio") return gpio::open_rig(profile, options);
#endif
    throw diag::UserError(fmt::format(
        "backend `{}` ({}) is not available in this build/stage of weave; use --backend sim", name, b.summary));
  }
  std::string known;
  for (const auto& b : backends())
    if (b.listed) known += fmt::format("{}{}", known.empty() ? "" : ", ", b.name);
  throw diag::UserError(fmt::format("unknown backend `{}` (known: {})", name, known));
}

}  // namespace weave::hal
