// Recovery under QEMU: the emulator's QEMU dies with it, and MCU resets at random rows, each followed by the command weave prints, end in the report of an uninterrupted run.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <random>
#include <set>
#include <thread>

#include "qemu_support.hpp"
#include "report_compare.hpp"

using namespace weave;

namespace {

/// The pid of `parent`'s child running `comm`, from /proc, or -1.
pid_t child_named(pid_t parent, const std::string& comm) {
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    // pid (comm) state ppid ...
    const std::size_t open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    int ppid = 0;
    char state = 0;
    std::sscanf(line.c_str() + close + 1, " %c %d", &state, &ppid);
    if (ppid == parent && line.substr(open + 1, close - open - 1).rfind(comm.substr(0, 15), 0) == 0)
      return static_cast<pid_t>(std::stoi(name));
  }
  return -1;
}

/// Whether `pid` is still a running (not dead, not zombie) process named `comm`.
bool running(pid_t pid, const std::string& comm) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t open = line.find('('), close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos) return false;
  if (line.substr(open + 1, close - open - 1).rfind(comm.substr(0, 15), 0) != 0) return false;  // pid reused
  char state = 0;
  std::sscanf(line.c_str() + close + 1, " %c", &state);
  return state != 'Z' && state != 'X';
}

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("qemu: SIGKILL of weave mcu-emulator takes its qemu-system-arm with it", "[qemu]") {
  test::require_qemu();
  test::TempDir dir("qemu-pdeathsig");
  test::QemuEmulator emu(dir, {"--speed", "0"});
  const pid_t qemu = child_named(emu.pid(), "qemu-system-arm");
  REQUIRE(qemu > 0);
  CHECK(running(qemu, "qemu-system-arm"));
  emu.kill_hard();
  // The kernel signals QEMU when its parent dies; poll (bounded) until it is gone.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (running(qemu, "qemu-system-arm") && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const bool survived = running(qemu, "qemu-system-arm");
  if (survived) ::kill(qemu, SIGKILL);  // the test started it: leave nothing behind
  CHECK_FALSE(survived);
}

TEST_CASE("qemu: 20 MCU resets at random rows, each followed by the command weave prints, weave what an "
          "uninterrupted run weaves",
          "[qemu][reset]") {
  test::require_qemu();
  test::TempDir dir("qemu-resets");
  // Paced: every motion takes at least one of the host's 20 ms status polls, so that a row is
  // under way when the journal shows it reached, at any machine speed.
  test::QemuEmulator emu(dir, {"--speed", "1"});
  const std::string profile = test::even_profile(dir, 0.002);
  const std::string job = test::data_path("acceptance/knit/sample3.wcode");
  const std::string journal = dir.file("job.journal"), report = dir.file("mcu.json");
  const auto sim = test::run({test::weave_exe(), "run", job, "--profile", profile, "--yes", "-q", "--report",
                              dir.file("sim.json")},
                             dir.path());
  REQUIRE(sim.exit_code == 0);
  // The resets land once the journal records these many commands done: 20 distinct points
  // drawn from the job's rows (3 commands a row), the last 10 rows before the end, so that the
  // host (20 ms or more for each motion that moves, a dozen a row) is still weaving when it is frozen, however
  // late this test's poll comes round.
  const std::size_t commands = 2 + 3 * 32;
  std::mt19937 rng(2512);
  std::set<std::size_t> points;
  std::uniform_int_distribution<std::size_t> pick(2, commands - 30);
  while (points.size() < 20) points.insert(pick(rng));

  std::vector<std::string> command{test::weave_exe(), "run", job, "--backend", "mcu", "--device", emu.device(),
                                   "--profile", profile, "--yes", "-q", "--journal", journal, "--report", report};
  int resets = 0, reported_by_host = 0;
  for (const std::size_t point : points) {
    INFO("reset " << resets + 1 << " at " << point << " commands done");
    const std::string err_path = dir.file("err" + std::to_string(resets) + ".txt");
    const std::size_t at_start = count_of(test::read_text(journal), "\ndone ");
    const pid_t pid = test::spawn(command, dir.file("out.txt"), err_path);
    // Wait until the job reaches the point (and this session has woven something), freeze
    // the host, reset the MCU, let the host go on: its next frame meets the rebooted MCU.
    const std::size_t target = std::max(point, at_start + 1);
    int status = 0;
    bool exited = false;
    while (count_of(test::read_text(journal), "\ndone ") < target) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (exited) FAIL("the host ended before the reset: " << test::read_text(err_path));
    ::kill(pid, SIGSTOP);
    emu.reset_mcu();
    ::kill(pid, SIGCONT);
    const int code = test::wait_exit(pid);
    const std::string err = test::read_text(err_path);
    INFO(err);
    REQUIRE(code == 1);
    ++resets;
    if (err.find("controller was reset during the job") != std::string::npos) ++reported_by_host;
    const std::string next = test::printed_command(err);
    REQUIRE(next.find("--resume --after-reset") != std::string::npos);
    command = test::shell_words(next);
  }
  const auto last = test::run(command, dir.path());
  INFO(last.err);
  REQUIRE(last.exit_code == 0);
  CHECK(resets == 20);
  CHECK(reported_by_host == 20);  // the host saw every reset itself and said what to type
  test::check_same_weaving(test::read_text(dir.file("sim.json")), test::read_text(report));
  const auto r = nlohmann::json::parse(test::read_text(report));
  CHECK(r.at("resumed").at("after_reset") == true);
  CHECK(r.at("resumed").at("earlier_sessions") == 20);  // the sessions before the last
}
