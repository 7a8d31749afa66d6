// The mcu backend against the native firmware behind the in-process emulator: reports equal the simulator's, with and without wire faults; refusals, e-stop and the REPL-level operations.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fcntl.h>
#include <poll.h>
#include <random>
#include <sys/socket.h>
#include <sys/un.h>
#include <thread>
#include <unistd.h>

#include "data_path.hpp"
#include "native.hpp"
#include "native_emulator.hpp"
#include "report_compare.hpp"
#include "temp_dir.hpp"
#include "weave/firmware/emulator.hpp"
#include "weave/hal/backends.hpp"
#include "weave/hal/fault.hpp"
#include "weave/hal/mcu.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/runtime/executor.hpp"
#include "weave/runtime/load.hpp"
#include "weave/protocol/protocol.hpp"
#include "weave/runtime/report.hpp"

using namespace weave;

namespace {

using test::NativeEmulator;

/// A listening unix socket at `path`, for a stand-in MCU that the host connects to.
int listen_unix(const std::string& path) {
  const int srv = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  REQUIRE(::bind(srv, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  REQUIRE(::listen(srv, 4) == 0);
  return srv;
}

class Yes final : public runtime::Operator {
public:
  Decision confirm_pause(const runtime::Step&) override { return Decision::resume; }
  Decision on_interrupt(const runtime::Step&) override { return Decision::resume; }
};

std::string run_report(hal::Machine& m, const runtime::Job& job) {
  Yes op;
  runtime::Executor ex(job, m, nullptr, &op);
  ex.run();
  return runtime::report_json(ex, m);
}

}  // namespace

TEST_CASE("mcu backend: sample jobs on the native firmware report what the simulator reports", "[mcu]") {
  test::TempDir dir("mcu-native");
  NativeEmulator emu(dir.file("s"));
  for (const char* name : {"sample1", "sample2", "sample3"}) {
    hal::Profile profile = hal::Profile::prototype();
    const runtime::Job job = runtime::load_job(test::data_path(std::string("acceptance/knit/") + name + ".wcode"), profile);
    hal::BackendOptions o;
    o.device = emu.device();
    auto m = hal::open_backend("mcu", profile, o);
    CHECK(m->backend_name() == "mcu");
    test::check_same_weaving(runtime::dry_run(job, profile).report, run_report(*m, job));
  }
}

TEST_CASE("mcu backend: drops, corruption, duplicates and delay on the wire change nothing", "[mcu]") {
  test::TempDir dir("mcu-faults");
  NativeEmulator emu(dir.file("s"), "drop=0.05,corrupt=0.05,dup=0.02,delay=1,seed=11");
  hal::Profile profile = hal::Profile::prototype();
  const runtime::Job job = runtime::load_job(test::data_path("acceptance/knit/sample1.wcode"), profile);
  hal::McuMachine m(profile, emu.device());
  test::check_same_weaving(runtime::dry_run(job, profile).report, run_report(m, job));
  CHECK(m.stats().retransmissions > 0);
}

TEST_CASE("mcu backend: the MCU refuses an unsafe motion on its own, with the host's wording", "[mcu]") {
  test::TempDir dir("mcu-refuse");
  NativeEmulator emu(dir.file("s"));
  hal::McuMachine m(hal::Profile::prototype(), emu.device());
  m.reset();
  m.home(hal::Side::left);
  // The host's model is bypassed: the capability is called directly.
  CHECK_THROWS_WITH(m.shuttle().travel(hal::Side::left, 10), Catch::Contains("the shuttle is already on the left side"));
  CHECK(m.faulted());
  CHECK_THROWS_AS(m.limiters().set_closed(true), hal::Fault);
  m.reset();
  CHECK_FALSE(m.faulted());
  CHECK_FALSE(m.state().homed);
}

TEST_CASE("mcu backend: e-stop latches on the MCU and an MCU reset is reported, never ignored", "[mcu]") {
  test::TempDir dir("mcu-estop");
  NativeEmulator emu(dir.file("s"));
  hal::McuMachine m(hal::Profile::prototype(), emu.device());
  m.reset();
  m.home(hal::Side::left);
  m.estop();
  CHECK(m.faulted());
  CHECK_THROWS_WITH(m.jacquard().move_platform(hal::Platform::down), Catch::Contains("emergency stop"));
  m.reset();
  m.home(hal::Side::left);
  emu.reset_mcu_and_wait();  // the next frame reaches the rebooted firmware, at any speed
  CHECK_THROWS_WITH(m.jacquard().move_platform(hal::Platform::down), Catch::Contains("the MCU was reset"));
  CHECK(m.faulted());
  // reset() starts a new session with the rebooted MCU.
  m.reset();
  m.home(hal::Side::right);
  CHECK(m.state().homed);
}

TEST_CASE("mcu backend: bad devices and lengths are refused with what to do", "[mcu]") {
  CHECK_THROWS_WITH(hal::open_backend("mcu", hal::Profile::prototype(), {}), Catch::Contains("needs --device"));
  hal::BackendOptions o;
  o.device = "unix:/nonexistent/weave.sock";
  CHECK_THROWS_WITH(hal::open_backend("mcu", hal::Profile::prototype(), o), Catch::Contains("weave mcu-emulator"));
  o.device = "COM3";
  CHECK_THROWS_WITH(hal::open_backend("mcu", hal::Profile::prototype(), o), Catch::Contains("/dev/ttyXXX"));
  test::TempDir dir("mcu-len");
  NativeEmulator emu(dir.file("s"));
  {
    hal::McuMachine m(hal::Profile::prototype(), emu.device());
    m.reset();
    m.home(hal::Side::left);
    CHECK_THROWS_WITH(m.beams().release(hal::WarpBits{1, 1}, 0.0004), Catch::Contains("not a whole number"));
  }  // one host at a time: the next one connects after this one has gone
  hal::Profile wide = hal::Profile::prototype();
  wide.warps = 200;
  CHECK_THROWS_WITH(hal::McuMachine(wide, emu.device()), Catch::Contains("drives 100 warps"));
}

TEST_CASE("mcu backend: a serial device in raw mode (a pseudo-terminal to the native firmware)", "[mcu]") {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  REQUIRE(master >= 0);
  REQUIRE(::grantpt(master) == 0);
  REQUIRE(::unlockpt(master) == 0);
  const std::string slave = ::ptsname(master);
  firmware::NativeMcu mcu;
  std::atomic<bool> stop{false};
  std::thread t([&] { mcu.serve(master, stop); });
  {
    hal::Profile profile = hal::Profile::prototype();
    const runtime::Job job = runtime::load_job(test::data_path("acceptance/knit/sample1.wcode"), profile);
    hal::BackendOptions o;
    o.device = slave;
    o.baud = 115200;
    auto m = hal::open_backend("mcu", profile, o);
    test::check_same_weaving(runtime::dry_run(job, profile).report, run_report(*m, job));
    o.baud = 12345;
    CHECK_THROWS_WITH(hal::open_backend("mcu", profile, o), Catch::Contains("--baud 12345"));
  }
  stop.store(true);
  t.join();
  ::close(master);
}

TEST_CASE("mcu backend: an MCU answering random frames is refused, never trusted", "[mcu][fuzz]") {
  test::TempDir dir("mcu-fuzz");
  const std::string path = dir.file("s");
  const int srv = listen_unix(path);
  std::atomic<bool> stop{false};
  std::thread fake([&] {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> byte(0, 255);
    while (!stop.load()) {
      pollfd p{srv, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const int c = ::accept(srv, nullptr, nullptr);
      protocol::Parser parser;
      uint8_t buf[512];
      for (;;) {
        const ssize_t n = ::read(c, buf, sizeof buf);
        if (n <= 0) break;
        for (ssize_t i = 0; i < n; ++i) {
          if (parser.feed(buf[i]) != protocol::Parser::Result::frame) continue;
          // A reply with the right sequence number and a plausible type, but random content.
          protocol::Frame f;
          f.seq = parser.frame().seq;
          const uint8_t types[] = {0x80, 0x81, 0x82, 0x84, 0x85};
          f.type = protocol::Type(types[byte(rng) % 5]);
          f.len = static_cast<uint8_t>(byte(rng) % 100);
          for (int k = 0; k < f.len; ++k) f.payload[k] = static_cast<uint8_t>(byte(rng));
          uint8_t out[protocol::kMaxFrame];
          const size_t len = protocol::encode(f, out);
          if (::write(c, out, len) < 0) break;
        }
      }
      ::close(c);
    }
  });
  int refused = 0;
  for (int i = 0; i < 100; ++i) {
    try {
      hal::McuMachine m(hal::Profile::prototype(), "unix:" + path);
      m.reset();
      m.home(hal::Side::left);
    } catch (const diag::UserError&) {
      ++refused;
    } catch (const hal::Fault&) {
      ++refused;
    }
  }
  stop.store(true);
  fake.join();
  ::close(srv);
  CHECK(refused == 100);
}

TEST_CASE("mcu backend: an e-stop frame lost on the wire is sent again until the MCU confirms", "[mcu]") {
  test::TempDir dir("mcu-estop-lossy");
  NativeEmulator emu(dir.file("s"), "drop=0.4,seed=21");
  hal::McuMachine m(hal::Profile::prototype(), emu.device());
  m.reset();
  m.home(hal::Side::left);
  for (int i = 0; i < 5; ++i) {
    m.estop();
    CHECK_THROWS_WITH(m.jacquard().move_platform(hal::Platform::down), Catch::Contains("emergency stop"));
    m.refresh();
    CHECK(m.state().faulted);
    CHECK(m.state().fault == "emergency stop");
    m.reset();
    m.home(hal::Side::left);
  }
}

TEST_CASE("mcu backend: an MCU that comes back from a reset already configured is caught by its boot nonce", "[mcu]") {
  // The real firmware behind a relay that sees the host's frames. After the MCU's reset the
  // relay replays the host's own configuration to it (as a controller that restores its
  // configuration after a brown-out would be), so the MCU answers the next motion normally:
  // only the new boot nonce in the reply tells the host that the machine's state was lost.
  test::TempDir dir("mcu-nonce");
  const std::string path = dir.file("s");
  const int srv = listen_unix(path);
  int sv[2];
  REQUIRE(::socketpair(AF_UNIX, SOCK_STREAM, 0, sv) == 0);
  firmware::NativeMcu mcu;
  std::atomic<bool> stop{false};
  std::thread board([&] { mcu.serve(sv[1], stop); });
  std::atomic<bool> inject{false}, injected{false};
  std::thread relay([&] {
    pollfd l{srv, POLLIN, 0};
    while (!stop.load() && ::poll(&l, 1, 20) <= 0) {
    }
    if (stop.load()) return;
    const int host = ::accept(srv, nullptr, nullptr);
    protocol::Parser from_host;
    protocol::Frame config;
    bool have_config = false;
    uint16_t last_seq = 0;
    uint8_t buf[512];
    while (!stop.load()) {
      if (inject.exchange(false) && have_config) {
        // The host's configuration again, under the number of its last frame: the MCU (which
        // after a reset takes any number) then expects the host's next one.
        config.seq = last_seq;
        uint8_t out[protocol::kMaxFrame];
        const size_t n = protocol::encode(config, out);
        REQUIRE(::write(sv[0], out, n) == static_cast<ssize_t>(n));
        injected.store(true);
      }
      pollfd p[2] = {{host, POLLIN, 0}, {sv[0], POLLIN, 0}};
      if (::poll(p, 2, 5) <= 0) continue;
      if (p[0].revents & POLLIN) {
        const ssize_t n = ::read(host, buf, sizeof buf);
        if (n <= 0) break;
        for (ssize_t i = 0; i < n; ++i)
          if (from_host.feed(buf[i]) == protocol::Parser::Result::frame) {
            const protocol::Frame& f = from_host.frame();
            if (f.seq != protocol::kOutOfBand) last_seq = f.seq;
            if (f.type == protocol::Type::config) config = f, have_config = true;
          }
        REQUIRE(::write(sv[0], buf, static_cast<size_t>(n)) == n);
      }
      if (p[1].revents & POLLIN) {
        const ssize_t n = ::read(sv[0], buf, sizeof buf);
        if (n <= 0) break;
        REQUIRE(::write(host, buf, static_cast<size_t>(n)) == n);  // a duplicate reply the host ignores as stale
      }
    }
    ::close(host);
  });
  {
    hal::McuMachine m(hal::Profile::prototype(), "unix:" + path);
    m.reset();
    m.home(hal::Side::left);
    const unsigned before = mcu.resets_done();
    mcu.reset();
    for (int i = 0; i < 10000 && mcu.resets_done() == before; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    REQUIRE(mcu.resets_done() == before + 1);
    inject.store(true);
    for (int i = 0; i < 10000 && !injected.load(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    REQUIRE(injected.load());
    // Its ack reaches the host as a stale duplicate, ignored; the config precedes the motion on the wire.
    CHECK_THROWS_WITH(m.jacquard().move_platform(hal::Platform::down),
                      Catch::Contains("the MCU was reset") && Catch::Contains("boot nonce"));
    CHECK(m.faulted());
  }
  stop.store(true);
  relay.join();
  board.join();
  ::close(sv[0]);
  ::close(sv[1]);
  ::close(srv);
}
