// End to end under QEMU: `weave mcu-emulator` runs the qemu board's image; `weave run --backend mcu` must report what the simulator reports, survive faults, SIGKILL and resume, and stop safely on watchdog, e-stop and MCU reset.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>

#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "data_path.hpp"
#include "process.hpp"
#include "qemu_support.hpp"
#include "report_compare.hpp"
#include "temp_dir.hpp"
#include "weave/diag/atomic_file.hpp"

using namespace weave;

namespace {

using Emulator = test::QemuEmulator;
using test::even_profile;
using test::require_qemu;

std::string read(const std::string& path) { return test::read_text(path); }

std::string sim_report(const test::TempDir& dir, const std::string& job) {
  const std::string r = dir.file("sim.json");
  const auto res = test::run({test::weave_exe(), "run", job, "--backend", "sim", "--yes", "-q", "--report", r}, dir.path());
  REQUIRE(res.exit_code == 0);
  return read(r);
}

std::vector<std::string> mcu_run(const Emulator& emu, const std::string& job, const std::string& report,
                                 std::vector<std::string> extra = {}) {
  std::vector<std::string> a{test::weave_exe(), "run", job, "--backend", "mcu", "--device", emu.device(), "--yes", "-q",
                             "--report", report};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::string repl_status(const test::TempDir& dir, const Emulator& emu) {
  const auto r = test::run({test::weave_exe(), "repl", "--backend", "mcu", "--device", emu.device()}, dir.path(),
                           "status\nquit\n");
  return r.out + r.err;
}

}  // namespace

TEST_CASE("qemu: weave run on the qemu board reports what the simulator reports", "[qemu]") {
  require_qemu();
  test::TempDir dir("qemu-clean");
  Emulator emu(dir, {"--speed", "0"});
  for (const char* name : {"sample1", "sample3"}) {
    const std::string job = test::data_path(std::string("acceptance/knit/") + name + ".wcode");
    const auto res = test::run(mcu_run(emu, job, dir.file("mcu.json")), dir.path());
    INFO(res.err);
    REQUIRE(res.exit_code == 0);
    test::check_same_weaving(sim_report(dir, job), read(dir.file("mcu.json")));
  }
}

TEST_CASE("qemu: the hemisphere example, compiled, weaves on the qemu board as on the simulator", "[qemu]") {
  require_qemu();
  test::TempDir dir("qemu-dome");
  const auto c = test::run({test::weave_exe(), "compile", test::source_path("examples/hemisphere.weave"), "-o",
                            dir.file("out"), "--no-predict"},
                           dir.path());
  INFO(c.err);
  REQUIRE(c.exit_code == 0);
  Emulator emu(dir, {"--speed", "0"});
  const std::string job = dir.file("out/dome.wcode");
  const auto res = test::run(mcu_run(emu, job, dir.file("mcu.json")), dir.path());
  INFO(res.err);
  REQUIRE(res.exit_code == 0);
  test::check_same_weaving(sim_report(dir, job), read(dir.file("mcu.json")));
}

TEST_CASE("qemu: rows with two C lines weave on the qemu board, each beam paying out every release (mrel11)",
          "[qemu][releases]") {
  require_qemu();
  test::TempDir dir("qemu-releases");
  // Four warps, s_h 2 mm; rows 2 and 3 release warps 3 and 4 twice (a float): warp 1 pays 4 x 2 mm,
  // warp 2 4 x 2 mm, warps 3 and 4 6 x 2 mm.
  const std::string job = dir.file("two_c.wcode");
  diag::write_file_atomic(job,
                          "@stitch width_mm=2 height_mm=2\nA\nB0101\nC1111\nD0\nB1010\nC1111\nC0011\nD1\n"
                          "B0101\nC1111\nC0011\nD0\nB1010\nC1111\nD1\nE\n");
  Emulator emu(dir, {"--speed", "0"});
  const auto res = test::run(mcu_run(emu, job, dir.file("mcu.json")), dir.path());
  INFO(res.err);
  REQUIRE(res.exit_code == 0);
  const auto mcu = nlohmann::json::parse(read(dir.file("mcu.json")));
  CHECK(mcu.at("completed") == true);
  CHECK(mcu.at("rows_woven") == 4);
  const auto warp = mcu.at("warp_consumption_mm").get<std::vector<double>>();
  REQUIRE(warp.size() >= 4);
  CHECK(warp[0] == Approx(8.0));
  CHECK(warp[1] == Approx(8.0));
  CHECK(warp[2] == Approx(12.0));
  CHECK(warp[3] == Approx(12.0));
  test::check_same_weaving(sim_report(dir, job), read(dir.file("mcu.json")));
}

TEST_CASE("qemu: 5 % drop, 5 % corruption and 2 % duplicates on the wire change nothing", "[qemu]") {
  require_qemu();
  test::TempDir dir("qemu-faults");
  Emulator emu(dir, {"--speed", "0", "--faults", "drop=0.05,corrupt=0.05,dup=0.02,seed=5"});
  const std::string job = test::data_path("acceptance/knit/sample2.wcode");
  const auto res = test::run(mcu_run(emu, job, dir.file("mcu.json")), dir.path());
  INFO(res.err);
  REQUIRE(res.exit_code == 0);
  test::check_same_weaving(sim_report(dir, job), read(dir.file("mcu.json")));
}

TEST_CASE("qemu: the host SIGKILLed at random moments and resumed finishes exactly once", "[qemu]") {
  require_qemu();
  test::TempDir dir("qemu-kill");
  Emulator emu(dir, {"--speed", "0"});
  const std::string job = test::data_path("acceptance/knit/sample3.wcode");
  const std::string journal = dir.file("job.journal");
  const std::string report = dir.file("mcu.json");
  // Three kills at points the host reaches (WEAVE_TEST_KILL, docs/testing.md): after a committed
  // motion, between a motion the MCU performed and its commit, after a committed motion; then one
  // asynchronous kill once the host has begun its journal (it may instead finish: at any speed of
  // host or QEMU either is right); then sessions that finish. A session resumes only when a
  // journal exists (a kill before it leaves nothing to resume: the operator starts again).
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> delay_us(0, 20000);
  std::uniform_int_distribution<int> motion(1, 60);
  int kills = 0;
  bool done = false;
  for (int session = 0; session < 6 && !done; ++session) {
    std::vector<std::string> extra{"--journal", journal};
    if (std::filesystem::exists(journal)) extra.push_back("--resume");
    std::vector<std::string> env;
    if (session <= 2)
      env.push_back(fmt::format("WEAVE_TEST_KILL={}:{}", session == 1 ? "perform" : "commit", motion(rng)));
    const pid_t pid = test::spawn(mcu_run(emu, job, report, extra), dir.file("out.txt"), dir.file("err.txt"), "", env);
    if (session == 3) {
      while (!std::filesystem::exists(journal) && !test::has_exited(pid))
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
      ::kill(pid, SIGKILL);
    }
    const int code = test::wait_exit(pid);
    INFO("session " << session << ": " << read(dir.file("err.txt")));
    if (code == -SIGKILL) {
      ++kills;
      continue;
    }
    REQUIRE(code == 0);
    REQUIRE(session >= 3);  // the hooked kills lie within the job (60 motions each, of several hundred)
    done = true;
  }
  REQUIRE(done);
  CHECK(kills >= 3);
  test::check_same_weaving(sim_report(dir, job), read(report));
}

TEST_CASE("qemu: a host stopped with SIGSTOP makes the MCU fault within the watchdog time, nothing moves after",
          "[qemu]") {
  require_qemu();
  test::TempDir dir("qemu-stop");
  Emulator emu(dir, {"--speed", "1"});
  const std::string profile = even_profile(dir, 2.5);
  bool tripped = false;
  std::string status;
  // Every motion takes 2.5 s: the stop 0.5 s after the job's first command began lands in its
  // first motion (reset) with more than the watchdog's 1 s still to go.
  for (int attempt = 0; attempt < 2 && !tripped; ++attempt) {
    const std::string log = dir.file("run" + std::to_string(attempt) + ".log");
    const pid_t pid = test::spawn(mcu_run(emu, test::data_path("acceptance/knit/sample1.wcode"), dir.file("r.json"),
                                          {"--profile", profile, "--log", log}),
                                  dir.file("out.txt"), dir.file("err.txt"));
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (read(log).find("begin") == std::string::npos && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ::kill(pid, SIGSTOP);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // watchdog 1 s
    ::kill(pid, SIGKILL);
    test::wait_exit(pid);
    status = repl_status(dir, emu);
    tripped = status.find("watchdog") != std::string::npos;
  }
  INFO(status);
  REQUIRE(tripped);
  CHECK(status.find("faulted yes") != std::string::npos);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  const std::string later = repl_status(dir, emu);
  CHECK(later == status);  // same machine time, positions and counters: nothing moved
}

TEST_CASE("qemu: e-stop latches on the MCU and every later motion is refused until reset", "[qemu]") {
  require_qemu();
  test::TempDir dir("qemu-estop");
  Emulator emu(dir, {"--speed", "0"});
  const auto r = test::run({test::weave_exe(), "repl", "--backend", "mcu", "--device", emu.device()}, dir.path(),
                           "home\nestop\nlift 0101\nstatus\nhome\nstatus\nquit\n");
  const std::string all = r.out + r.err;
  INFO(all);
  CHECK(r.exit_code == 1);  // the lift failed
  CHECK(all.find("emergency stop") != std::string::npos);
  CHECK(all.find("homed yes  faulted no") != std::string::npos);  // `home` resets and homes again
}

TEST_CASE("qemu: an MCU reset mid-job stops the host with an error naming the row", "[qemu]") {
  require_qemu();
  test::TempDir dir("qemu-reset");
  Emulator emu(dir, {"--speed", "1"});
  const std::string profile = even_profile(dir, 0.02);
  const std::string log = dir.file("run.log");
  const pid_t pid = test::spawn(mcu_run(emu, test::data_path("acceptance/knit/sample1.wcode"), dir.file("r.json"),
                                        {"--profile", profile, "--log", log}),
                                dir.file("out.txt"), dir.file("err.txt"));
  // The job takes ~6 s (288 motions of 20 ms); reset the MCU once a few rows are under way.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (read(log).find(", B") == std::string::npos && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  emu.reset_mcu();
  const int code = test::wait_exit(pid);
  const std::string err = read(dir.file("err.txt"));
  INFO(err);
  CHECK(code == 1);
  CHECK(err.find("the MCU was reset") != std::string::npos);
  CHECK(err.find("row ") != std::string::npos);
}
