// `weave run|repl --backend gpio` end to end on the virtual chip: reports, sigrok-cli decoding of the trace, faults, signals, no chip.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "../../runtime/process.hpp"
#include "../../runtime/temp_dir.hpp"
#include "data_path.hpp"
#include "vcd.hpp"
#include "slurp.hpp"

using namespace weave;
using weave::test::TempDir;

namespace {

using weave::test::slurp;

/// The report without the backend's name: everything else must equal the simulator's.
nlohmann::json report(const std::string& path) {
  auto j = nlohmann::json::parse(slurp(path));
  j.erase("backend");
  return j;
}

/// A 16-warp job of `rows` rows with varied lift and release patterns.
std::string job16(int rows) {
  std::string w = "@machine warps=16\nA\n";
  for (int r = 0; r < rows; ++r) {
    std::string b, c;
    for (int i = 0; i < 16; ++i) {
      b.push_back(((i * 7 + r * 3) % 5) < 2 ? '1' : '0');
      c.push_back(b.back() == '0' && (i + r) % 7 == 0 ? '0' : '1');  // only a warp left down may be held
    }
    w += "B" + b + "\nC" + c + "\nD" + std::to_string(r % 2) + "\n";
  }
  return w + "E\n";
}

/// The B payloads of a W-code file, each padded to `warps`.
std::vector<std::string> lifts(const std::string& wcode_path, int warps) {
  std::vector<std::string> out;
  std::istringstream in(slurp(wcode_path));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] == 'B') out.push_back(line.substr(1) + std::string(warps - (line.size() - 1), '0'));
  return out;
}

/// The solenoid frames sigrok-cli's SPI decoder reads from the trace, as warp bit strings.
std::vector<std::string> sigrok_frames(const std::string& vcd, int warps) {
  REQUIRE(std::system("command -v sigrok-cli > /dev/null") == 0);  // scripts/bootstrap installs it
  const std::string cmd = "sigrok-cli -I vcd -i '" + vcd + "' -P spi:clk=sol_clock:mosi=sol_data -A spi=mosi-data";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::vector<int> bytes;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) {
    unsigned v = 0;
    if (std::sscanf(buf, "spi-1: %x", &v) == 1) bytes.push_back(static_cast<int>(v));
  }
  REQUIRE(::pclose(p) == 0);
  const int per = (warps + 7) / 8;
  REQUIRE(bytes.size() % per == 0);
  std::vector<std::string> frames;
  for (std::size_t f = 0; f < bytes.size(); f += per) {
    std::string s;
    for (int k = 0; k < per; ++k)
      for (int b = 7; b >= 0; --b) s.push_back((bytes[f + k] >> b) & 1 ? '1' : '0');
    frames.push_back(s.substr(0, warps));
  }
  return frames;
}

/// Steps per beam from the trace alone: the beam chain's latched gates times the beam_step
/// pulses, signed by motor_dir, counted only while motor_enable (active low) is low.
std::vector<long> beam_steps(const test::Vcd& vcd, int warps) {
  auto v = vcd.initial;
  const int chain = (warps + 7) / 8 * 8;
  std::vector<int> shift(chain, 0), gate(chain, 0);
  std::vector<long> steps(warps, 0);
  for (const auto& c : vcd.changes) {
    const bool rising = c.value == 1 && v[c.signal] == 0;
    v[c.signal] = c.value;
    if (!rising) continue;
    if (c.signal == "beam_clock") {
      shift.erase(shift.begin());
      shift.push_back(v["beam_data"]);
    } else if (c.signal == "beam_latch") {
      gate = shift;
    } else if (c.signal == "beam_step" && v["motor_enable"] == 0) {
      for (int i = 0; i < warps; ++i)
        if (gate[i]) steps[i] += v["motor_dir"] ? 1 : -1;
    }
  }
  return steps;
}

/// Waits until the rig has requested its lines (the virtual chip's trace is open), then a little more.
void wait_for_rig(const std::string& vcd) {
  for (int i = 0; i < 1000 && !std::filesystem::exists(vcd + ".tmp"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
}

test::ProcessResult weave_run(const TempDir& dir, const std::vector<std::string>& args) {
  std::vector<std::string> a{test::weave_exe(), "run"};
  a.insert(a.end(), args.begin(), args.end());
  return test::run(a, dir.path().string());
}

}  // namespace

TEST_CASE("gpio run: reports equal the simulator's and sigrok-cli reads the B patterns back in order", "[gpio][cli]") {
  TempDir dir("equal");
  const std::string j16 = dir.file("job16.wcode");
  diag::write_file_atomic(j16, job16(40));
  for (const std::string& job : {test::data_path("acceptance/knit/sample1.wcode"), j16}) {
    INFO(job);
    const auto sim = weave_run(dir, {job, "--backend", "sim", "--machine-warps", "16", "--yes", "--report", dir.file("sim.json"), "-q"});
    REQUIRE(sim.exit_code == 0);
    const std::string vcd = dir.file("t.vcd");
    const auto gpio = weave_run(dir, {job, "--backend", "gpio", "--device", "virtual:" + vcd, "--yes", "--report",
                                      dir.file("gpio.json"), "-q"});
    INFO(gpio.err);
    REQUIRE(gpio.exit_code == 0);
    CHECK(report(dir.file("gpio.json")) == report(dir.file("sim.json")));
    CHECK(sigrok_frames(vcd, 16) == lifts(job, 16));
    // Every beam stepped exactly its paid-out length x 50 steps/mm (the default pin map).
    const auto warp = nlohmann::json::parse(slurp(dir.file("gpio.json"))).at("warp_consumption_mm").get<std::vector<double>>();
    const auto steps = beam_steps(test::read_vcd(vcd), 16);
    for (std::size_t i = 0; i < 16; ++i) CHECK(steps[i] == (i < warp.size() ? std::lround(warp[i] * 50) : 0));
  }
}

TEST_CASE("gpio run: a pin map's own steps per mm and a 200-row job", "[gpio][cli]") {
  TempDir dir("pins");
  const std::string job = dir.file("job200.wcode");
  diag::write_file_atomic(job, job16(200));
  const std::string pins = dir.file("pins.json");
  diag::write_file_atomic(pins, R"({"beams": {"steps_per_mm": 13.7}})");
  const std::string vcd = dir.file("t.vcd");
  const auto r = weave_run(dir, {job, "--backend", "gpio", "--device", "virtual:" + vcd, "--pins", pins, "--report",
                                 dir.file("r.json"), "-q"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(slurp(dir.file("r.json")));
  CHECK(j.at("rows_woven") == 200);
  const auto warp = j.at("warp_consumption_mm").get<std::vector<double>>();
  const auto steps = beam_steps(test::read_vcd(vcd), 16);
  for (std::size_t i = 0; i < 16; ++i) CHECK(steps[i] == std::lround(warp[i] * 13.7));
  CHECK(std::filesystem::file_size(vcd) < 16u * 1024 * 1024);
}

TEST_CASE("gpio run: a position sensor that never arrives stops the job with a fault and safe lines", "[gpio][cli]") {
  TempDir dir("stuck");
  const std::string pins = dir.file("pins.json");
  diag::write_file_atomic(pins, R"({"virtual": {"stuck_sensors": ["shuttle_left"]}})");
  const std::string vcd = dir.file("t.vcd");
  const auto r = weave_run(dir, {test::data_path("acceptance/knit/sample1.wcode"), "--backend", "gpio", "--device",
                                 "virtual:" + vcd, "--pins", pins, "--report", dir.file("r.json"), "-q"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("position sensor `shuttle_left` (line GPIO9) did not trigger within 500 ms"));
  CHECK(nlohmann::json::parse(slurp(dir.file("r.json"))).at("rows_woven") == 0);
  CHECK_FALSE(std::filesystem::exists(vcd + ".tmp"));
  const auto end = test::read_vcd(vcd).final();
  CHECK(end.at("motor_enable") == 1);  // drivers disabled
  CHECK(end.at("shuttle_step") == 0);
  CHECK(end.at("sol_clear") == 1);     // the chain's clear released after clearing
}

TEST_CASE("gpio run: SIGTERM and SIGINT stop the rig, set the lines safe and release them", "[gpio][cli]") {
  for (const int sig : {SIGTERM, SIGINT}) {
    INFO("signal " << sig);
    TempDir dir("signal");
    const std::string vcd = dir.file("t.vcd");
    const pid_t pid = test::spawn({test::weave_exe(), "run", test::data_path("acceptance/knit/sample1.wcode"), "--backend",
                                   "gpio", "--device", "virtual:" + vcd, "--speed", "2", "--yes", "-q"},
                                  dir.file("out.txt"), dir.file("err.txt"));
    wait_for_rig(vcd);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ::kill(pid, sig);
    const int code = test::wait_exit(pid);
    const std::string err = slurp(dir.file("err.txt"));
    INFO(err);
    CHECK(code == 1);
    CHECK_THAT(err, Catch::Contains(sig == SIGTERM ? "emergency stop (SIGTERM)" : "stopped"));
    REQUIRE(std::filesystem::exists(vcd));
    CHECK_FALSE(std::filesystem::exists(vcd + ".tmp"));
    const auto end = test::read_vcd(vcd).final();
    CHECK(end.at("motor_enable") == 1);
    for (const char* s : {"platform_step", "reed_step", "shuttle_step", "weft_step", "beam_step"}) CHECK(end.at(s) == 0);
  }
}

TEST_CASE("gpio repl: SIGTERM while it waits for input sets the lines safe and releases them", "[gpio][cli]") {
  TempDir dir("replterm");
  const std::string fifo = dir.file("in");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const int keep = ::open(fifo.c_str(), O_RDWR);  // a writer that never writes: the REPL waits
  const std::string vcd = dir.file("t.vcd");
  const pid_t pid = test::spawn({test::weave_exe(), "repl", test::data_path("acceptance/knit/sample1.wcode"), "--backend",
                                 "gpio", "--device", "virtual:" + vcd},
                                dir.file("out.txt"), dir.file("err.txt"), fifo);
  wait_for_rig(vcd);
  ::kill(pid, SIGTERM);
  const int code = test::wait_exit(pid);
  ::close(keep);
  CHECK(code == 1);
  CHECK_THAT(slurp(dir.file("err.txt")), Catch::Contains("SIGTERM: the GPIO rig is stopped, its lines are set safe and released"));
  CHECK_FALSE(std::filesystem::exists(vcd + ".tmp"));
  CHECK(test::read_vcd(vcd).final().at("motor_enable") == 1);
}

TEST_CASE("gpio run: with no chip present the libgpiod path says which chip, and bad usage is refused", "[gpio][cli]") {
  TempDir dir("nochip");
  const auto r = weave_run(dir, {test::data_path("acceptance/knit/sample1.wcode"), "--backend", "gpio", "--device", "gpiochip7"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot open GPIO chip `gpiochip7`"));
  const auto none = weave_run(dir, {test::data_path("acceptance/knit/sample1.wcode"), "--backend", "gpio"});
  CHECK(none.exit_code == 1);
  CHECK_THAT(none.err, Catch::Contains("needs --device"));
  const auto resume = weave_run(dir, {test::data_path("acceptance/knit/sample1.wcode"), "--backend", "gpio", "--device",
                                      "virtual:" + dir.file("t.vcd"), "--journal", dir.file("j"), "--resume"});
  CHECK(resume.exit_code == 2);
  CHECK_THAT(resume.err, Catch::Contains("--resume is not available on the GPIO bench rig"));
}

TEST_CASE("gpio repl: rows step on the virtual chip", "[gpio][cli]") {
  TempDir dir("repl");
  const std::string vcd = dir.file("t.vcd");
  const auto r = test::run({test::weave_exe(), "repl", test::data_path("acceptance/knit/sample1.wcode"), "--backend", "gpio",
                            "--device", "virtual:" + vcd},
                           dir.path().string(), "step 3\nstatus\nlift 11000000000000\nquit\n");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("row: 3/18"));
  CHECK_THAT(r.out, Catch::Contains("backend gpio"));
  const auto frames = sigrok_frames(vcd, 16);
  REQUIRE(frames.size() == 4);
  CHECK(frames.back() == "1100000000000000");
}
