// `weave mcu-emulator`: the machine's firmware under QEMU (or natively) behind a Unix socket, with fault injection.
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "command.hpp"
#include "weave/firmware/emulator.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::cli {

namespace {

firmware::EmulatorSignals* g_signals = nullptr;

extern "C" void on_emulator_signal(int sig) {
  if (!g_signals) return;
  if (sig == SIGUSR1)
    g_signals->reset.store(true);
  else
    g_signals->stop.store(true);
}

struct EmulatorCliOptions {
  firmware::EmulatorOptions o;
  std::string faults;
};

int run_mcu_emulator(EmulatorCliOptions& c) {
  if (!c.faults.empty()) {
    try {
      c.o.faults = firmware::parse_faults(c.faults);
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "weave mcu-emulator: {}\n", e.what());
      return bad_usage;
    }
  }
  static firmware::EmulatorSignals signals;
  g_signals = &signals;
  struct sigaction sa{};
  sa.sa_handler = on_emulator_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGUSR1}) sigaction(s, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    return firmware::run_emulator(c.o, signals, stderr);
  } catch (const std::runtime_error& e) {
    throw diag::UserError(fmt::format("weave mcu-emulator: {}", e.what()));
  }
}

}  // namespace

void register_mcu_emulator(Registry& r) {
  auto c = std::make_shared<EmulatorCliOptions>();
  CLI::App* app = r.add("mcu-emulator",
                        "Run the MCU firmware (QEMU stm32vldiscovery, or --native) behind a Unix socket for "
                        "`--backend mcu --device unix:PATH`; stays in the foreground; SIGUSR1 resets the MCU",
                        [c] { return run_mcu_emulator(*c); });
  app->add_option("--socket", c->o.socket, "listen on this Unix socket path")->required()->type_name("PATH");
  app->add_flag("--native", c->o.native, "run the native build of the firmware instead of QEMU");
  app->add_option("--speed", c->o.speed, "motions take machine time / X of real time (default 0: instantly)")
      ->check(speed_validator())
      ->type_name("X");
  app->add_option("--faults", c->faults, "inject faults on the wire: drop=P,corrupt=P,dup=P,delay=MS,seed=N")
      ->type_name("SPEC");
  app->add_option("--image", c->o.image, "the qemu board's firmware ELF (default: weave-fw-qemu.elf in $WEAVE_FIRMWARE, else in ../share/weave/firmware beside the executable, else the one this build made)")
      ->type_name("FILE");
}

}  // namespace weave::cli
