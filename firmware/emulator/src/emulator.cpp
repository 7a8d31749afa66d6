// The MCU emulator: starts the firmware (QEMU stm32vldiscovery or the native build), listens for the host and relays frames through the fault injector.
#include "weave/firmware/emulator.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <memory>
#include <poll.h>
#include <random>
#include <sstream>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "native.hpp"
#include "weave/diag/data_dir.hpp"
#include "weave/protocol/protocol.hpp"

namespace weave::firmware {

namespace proto = weave::protocol;
using Clock = std::chrono::steady_clock;

FaultSpec parse_faults(const std::string& text) {
  FaultSpec f;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--faults item `" + item + "`: expected KEY=VALUE (drop, corrupt, dup, delay, seed)");
    const std::string key = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
      throw std::invalid_argument("--faults " + key + "=`" + value + "`: not a number");
    if (key == "drop" || key == "corrupt" || key == "dup") {
      if (v < 0 || v >= 1) throw std::invalid_argument("--faults " + key + "=" + value + ": a probability in [0, 1) is needed");
      (key == "drop" ? f.drop : key == "corrupt" ? f.corrupt : f.dup) = v;
    } else if (key == "delay") {
      if (v < 0 || v > 10000 || v != std::floor(v))
        throw std::invalid_argument("--faults delay=" + value + ": whole milliseconds 0..10000 are needed");
      f.delay_ms = static_cast<int>(v);
    } else if (key == "seed") {
      if (v < 0 || v > 4294967295.0 || v != std::floor(v))
        throw std::invalid_argument("--faults seed=" + value + ": a whole number 0..4294967295 is needed");
      f.seed = static_cast<std::uint32_t>(v);
    } else {
      throw std::invalid_argument("--faults: unknown key `" + key + "` (known: drop, corrupt, dup, delay, seed)");
    }
  }
  return f;
}

std::string default_qemu_image() {
#ifdef WEAVE_FIRMWARE_BUILD_DIR
  const std::string build_tree = WEAVE_FIRMWARE_BUILD_DIR;
#else
  const std::string build_tree;  // this build made no images; an installed or $WEAVE_FIRMWARE one may exist
#endif
  const std::string dir = diag::data_dir("firmware", "WEAVE_FIRMWARE", build_tree);
  if (dir.empty()) return "";
  const std::string image = dir + "/weave-fw-qemu.elf";
  return ::access(image.c_str(), F_OK) == 0 || !build_tree.empty() ? image : "";
}

namespace {

std::runtime_error sys_error(const std::string& what) { return std::runtime_error(what + ": " + std::strerror(errno)); }

sockaddr_un unix_address(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(a.sun_path))
    throw std::runtime_error("socket path `" + path + "` must be 1.." + std::to_string(sizeof(a.sun_path) - 1) +
                             " characters");
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

int connect_unix(const std::string& path) {
  const sockaddr_un a = unix_address(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw sys_error("socket");
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

int listen_unix(const std::string& path) {
  const sockaddr_un a = unix_address(path);
  if (const int probe = connect_unix(path); probe >= 0) {
    ::close(probe);
    throw std::runtime_error("socket " + path + " is in use by another emulator");
  }
  ::unlink(path.c_str());  // a stale socket of an emulator that died
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw sys_error("socket");
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 1) != 0) {
    const auto e = sys_error("cannot listen on " + path);
    ::close(fd);
    throw e;
  }
  return fd;
}

void write_all(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

/// One direction of the wire: frames parsed, faults decided, delivery queued.
struct Wire {
  proto::Parser parser;
  struct Pending {
    Clock::time_point due;
    std::vector<std::uint8_t> bytes;
  };
  std::deque<Pending> queue;
  std::uint64_t frames = 0, dropped = 0, corrupted = 0, duplicated = 0;

  // Returns true when the frame is an emu_ack (for the emulator itself, not forwarded).
  bool feed(std::uint8_t b, const FaultSpec& f, std::mt19937& rng, bool to_host) {
    auto r = parser.feed(b);
    bool emu = false;
    while (r != proto::Parser::Result::none) {
      if (r == proto::Parser::Result::frame) {
        const proto::Frame& fr = parser.frame();
        if (to_host && fr.type == proto::Type::emu_ack) {
          emu = true;
        } else {
          std::vector<std::uint8_t> bytes(proto::kMaxFrame);
          bytes.resize(proto::encode(fr, bytes.data()));
          deliver(std::move(bytes), f, rng);
        }
      }
      r = parser.more();
    }
    return emu;
  }

  void deliver(std::vector<std::uint8_t> bytes, const FaultSpec& f, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    ++frames;
    if (f.drop > 0 && u(rng) < f.drop) {
      ++dropped;
      return;
    }
    if (f.corrupt > 0 && u(rng) < f.corrupt) {
      ++corrupted;
      std::uniform_int_distribution<std::size_t> at(0, bytes.size() * 8 - 1);
      const std::size_t bit = at(rng);
      bytes[bit / 8] = static_cast<std::uint8_t>(bytes[bit / 8] ^ (1u << (bit % 8)));
    }
    const auto due = Clock::now() + std::chrono::milliseconds(f.delay_ms);
    const bool twice = f.dup > 0 && u(rng) < f.dup;
    if (twice) {
      ++duplicated;
      queue.push_back({due, bytes});
    }
    queue.push_back({due, std::move(bytes)});
  }

  void flush(int fd) {
    const auto now = Clock::now();
    while (!queue.empty() && queue.front().due <= now) {
      if (fd >= 0) write_all(fd, queue.front().bytes.data(), queue.front().bytes.size());
      queue.pop_front();
    }
  }
};

/// The firmware side: a native core on a socketpair, or QEMU on a chardev socket.
class Mcu {
public:
  Mcu(const EmulatorOptions& o) : options_(o) {
    if (o.native) {
      int sv[2];
      if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) throw sys_error("socketpair");
      fd_ = sv[0];
      native_fd_ = sv[1];
      native_ = std::make_unique<NativeMcu>();
      thread_ = std::thread([this] { native_->serve(native_fd_, stop_); });
      return;
    }
    image_ = o.image.empty() ? default_qemu_image() : o.image;
    if (image_.empty())
      throw std::runtime_error("no firmware image for the qemu board: this weave was built without arm-none-eabi-gcc "
                               "(install gcc-arm-none-eabi, run scripts/bootstrap) or pass --image FILE; --native runs "
                               "the native build instead");
    if (::access(image_.c_str(), R_OK) != 0) throw sys_error("firmware image " + image_);
    serial_path_ = o.socket + ".qemu-serial";
    monitor_path_ = o.socket + ".qemu-monitor";
    ::unlink(serial_path_.c_str());
    ::unlink(monitor_path_.c_str());
    const std::vector<std::string> args{o.qemu, "-M", "stm32vldiscovery", "-nographic", "-nodefaults",
                                        "-chardev", "socket,id=mcu,path=" + serial_path_ + ",server=on,wait=off",
                                        "-serial", "chardev:mcu",
                                        "-monitor", "unix:" + monitor_path_ + ",server=on,wait=off",
                                        "-kernel", image_};
    // QEMU dies with the emulator, even a SIGKILLed one (which runs no destructor): the kernel
    // signals the child when the forking thread ends (the one that owns this Mcu, so never
    // earlier than the destructor would stop it), and a parent gone before prctl() is caught by
    // the getppid() check.
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ < 0) throw sys_error("fork");
    if (pid_ == 0) {
      if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(127);
      std::vector<char*> argv;
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      const int devnull = ::open("/dev/null", O_RDWR);
      if (devnull >= 0) {
        ::dup2(devnull, STDIN_FILENO);
        ::dup2(devnull, STDOUT_FILENO);
      }
      ::execvp(argv[0], argv.data());
      std::fprintf(stderr, "mcu-emulator: cannot run %s: %s (install qemu-system-arm)\n", argv[0], std::strerror(errno));
      ::_exit(127);
    }
    const auto until = Clock::now() + std::chrono::seconds(10);
    while ((fd_ = connect_unix(serial_path_)) < 0) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        throw std::runtime_error(o.qemu + " exited at start (status " + std::to_string(status) +
                                 "): is qemu-system-arm installed and the image " + image_ + " valid?");
      }
      if (Clock::now() > until) throw std::runtime_error("QEMU did not open its serial socket within 10 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    while ((monitor_fd_ = connect_unix(monitor_path_)) < 0) {
      if (Clock::now() > until) throw std::runtime_error("QEMU did not open its monitor socket within 10 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~Mcu() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    if (native_fd_ >= 0) ::close(native_fd_);
    if (fd_ >= 0) ::close(fd_);
    if (monitor_fd_ >= 0) ::close(monitor_fd_);
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
    if (!serial_path_.empty()) ::unlink(serial_path_.c_str());
    if (!monitor_path_.empty()) ::unlink(monitor_path_.c_str());
  }
  int fd() const { return fd_; }
  void reset() {
    if (native_) {
      // Done when it returns (the log's "MCU reset" then means it happened): the firmware's
      // loop turns every millisecond.
      const unsigned before = native_->resets_done();
      native_->reset();
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (native_->resets_done() == before && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      return;
    }
    const char cmd[] = "system_reset\n";
    write_all(monitor_fd_, reinterpret_cast<const std::uint8_t*>(cmd), sizeof cmd - 1);
  }
  /// Drains the monitor's chatter so that it never blocks QEMU.
  int monitor_fd() const { return monitor_fd_; }
  bool alive() {
    if (pid_ <= 0) return true;
    int status = 0;
    return ::waitpid(pid_, &status, WNOHANG) != pid_;
  }
  std::string what() const { return options_.native ? "native build" : "qemu stm32vldiscovery, image " + image_; }

private:
  const EmulatorOptions& options_;
  int fd_ = -1;
  int native_fd_ = -1;
  int monitor_fd_ = -1;
  pid_t pid_ = -1;
  std::string image_, serial_path_, monitor_path_;
  std::unique_ptr<NativeMcu> native_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

std::vector<std::uint8_t> emu_config_frame(double speed) {
  proto::Frame f;
  f.seq = proto::kOutOfBand;
  f.type = proto::Type::emu_config;
  proto::Writer w{f.payload, proto::kMaxPayload};
  w.u32(static_cast<std::uint32_t>(std::llround(speed * 1000)));
  f.len = static_cast<std::uint8_t>(w.n);
  std::vector<std::uint8_t> bytes(proto::kMaxFrame);
  bytes.resize(proto::encode(f, bytes.data()));
  return bytes;
}

}  // namespace

int run_emulator(const EmulatorOptions& o, EmulatorSignals& signals, std::FILE* log) {
  const int listen_fd = listen_unix(o.socket);
  struct Closer {
    int fd;
    std::string path;
    ~Closer() {
      ::close(fd);
      ::unlink(path.c_str());
    }
  } closer{listen_fd, o.socket};
  Mcu mcu(o);
  std::mt19937 rng(o.faults.seed);
  Wire to_mcu, to_host;
  const std::vector<std::uint8_t> speed_frame = emu_config_frame(o.speed);
  // The MCU is ready (and has the speed factor) once it answers the emulator's emu_config;
  // after a reset it is told again.
  bool configured = false;
  auto next_config = Clock::now();
  const auto give_up = Clock::now() + std::chrono::seconds(10);
  bool announced = false;
  bool reset_pending = false;  ///< the MCU was reset and has not answered since
  int client = -1;
  while (!signals.stop.load()) {
    const auto now = Clock::now();
    if (!configured && now >= next_config) {
      write_all(mcu.fd(), speed_frame.data(), speed_frame.size());
      next_config = now + std::chrono::milliseconds(100);
      if (!announced && now > give_up) throw std::runtime_error("the firmware did not answer within 10 s (" + mcu.what() + ")");
    }
    if (configured && !announced) {
      std::fprintf(log, "mcu-emulator: firmware %s; listening on unix:%s (speed %g%s%s)\n", mcu.what().c_str(),
                   o.socket.c_str(), o.speed, o.speed == 0 ? " = instantly" : "", o.faults.any() ? ", faults on" : "");
      std::fflush(log);
      announced = true;
    }
    if (signals.reset.exchange(false)) {
      mcu.reset();
      std::fprintf(log, "mcu-emulator: MCU reset\n");
      std::fflush(log);
      configured = false;
      reset_pending = true;
      next_config = Clock::now() + std::chrono::milliseconds(50);
    }
    if (!mcu.alive()) throw std::runtime_error("the firmware (" + mcu.what() + ") exited");
    int timeout = 20;
    for (const Wire* w : {&to_mcu, &to_host})
      if (!w->queue.empty())
        timeout = std::min<int>(timeout, static_cast<int>(std::max<long long>(
                                             0, std::chrono::duration_cast<std::chrono::milliseconds>(
                                                    w->queue.front().due - now).count())));
    // One host at a time: a second one waits in the listen backlog until the first has gone.
    pollfd p[4] = {{mcu.fd(), POLLIN, 0}, {announced && client < 0 ? listen_fd : -1, POLLIN, 0}, {client, POLLIN, 0},
                   {mcu.monitor_fd(), POLLIN, 0}};
    const int r = ::poll(p, 4, timeout);
    if (r < 0 && errno != EINTR) throw sys_error("poll");
    std::uint8_t buf[1024];
    if (r > 0 && (p[0].revents & (POLLIN | POLLHUP))) {
      const ssize_t n = ::read(mcu.fd(), buf, sizeof buf);
      if (n <= 0) throw std::runtime_error("the firmware (" + mcu.what() + ") closed its serial line");
      for (ssize_t i = 0; i < n; ++i)
        if (to_host.feed(buf[i], client >= 0 ? o.faults : FaultSpec{}, rng, true)) configured = true;
      if (client < 0) to_host.queue.clear();
      if (configured && reset_pending) {
        std::fprintf(log, "mcu-emulator: MCU answers again after its reset\n");
        std::fflush(log);
        reset_pending = false;
      }
    }
    if (r > 0 && (p[1].revents & POLLIN)) {
      const int c = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
      if (c >= 0) {
        client = c;
        to_mcu = Wire{};
        to_host.queue.clear();
      }
    }
    if (r > 0 && client >= 0 && (p[2].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t n = ::read(client, buf, sizeof buf);
      if (n <= 0) {
        ::close(client);
        client = -1;
        to_host.queue.clear();
      } else {
        for (ssize_t i = 0; i < n; ++i) to_mcu.feed(buf[i], o.faults, rng, false);
      }
    }
    if (r > 0 && mcu.monitor_fd() >= 0 && (p[3].revents & POLLIN)) {
      const ssize_t n = ::read(mcu.monitor_fd(), buf, sizeof buf);
      (void)n;
    }
    to_mcu.flush(mcu.fd());
    to_host.flush(client);
  }
  if (client >= 0) ::close(client);
  std::fprintf(log, "mcu-emulator: stopped (frames to the MCU %llu: %llu dropped, %llu corrupted, %llu duplicated; to the "
                    "host %llu: %llu dropped, %llu corrupted, %llu duplicated)\n",
               static_cast<unsigned long long>(to_mcu.frames), static_cast<unsigned long long>(to_mcu.dropped),
               static_cast<unsigned long long>(to_mcu.corrupted), static_cast<unsigned long long>(to_mcu.duplicated),
               static_cast<unsigned long long>(to_host.frames), static_cast<unsigned long long>(to_host.dropped),
               static_cast<unsigned long long>(to_host.corrupted), static_cast<unsigned long long>(to_host.duplicated));
  return 0;
}

}  // namespace weave::firmware
