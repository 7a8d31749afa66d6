// Console pieces of `weave run`: SIGINT counting, timestamped log, progress line, terminal prompts.
#include "weave/runtime/console.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"
#include "weave/runtime/report.hpp"

namespace weave::runtime {

namespace {

std::atomic<int> g_interrupts{0};

extern "C" void on_sigint(int) { g_interrupts.fetch_add(1); }

// A stop request counts as a second Ctrl-C: stop at the next safe point, no question asked.
extern "C" void on_stop_signal(int) { g_interrupts.fetch_add(2); }

// H:MM:SS, or "Dd HH:MM:SS" from a day on; negative and NaN read 0, and anything beyond
// 9999 days (a tiny --speed) reads ">9999d" rather than overflowing.
std::string clock_text(double seconds) {
  if (!(seconds > 0)) seconds = 0;
  if (seconds >= 9999.0 * 86400) return ">9999d";
  const auto s = static_cast<long long>(seconds + 0.5);
  const std::string hms = fmt::format("{:02}:{:02}", (s / 60) % 60, s % 60);
  if (s >= 86400) return fmt::format("{}d {:02}:{}", s / 86400, (s / 3600) % 24, hms);
  return fmt::format("{}:{}", s / 3600, hms);
}

const char* kind_word(Event::Kind k) {
  switch (k) {
    case Event::Kind::start: return "start";
    case Event::Kind::resume: return "resume";
    case Event::Kind::begin: return "begin";
    case Event::Kind::done: return "done";
    case Event::Kind::pause: return "pause";
    case Event::Kind::stop: return "stop";
    case Event::Kind::violation: return "refused";
    case Event::Kind::fault: return "fault";
  }
  return "?";
}

}  // namespace

std::atomic<int>& install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a prompt blocked in read() sees EINTR on the second Ctrl-C
  ::sigaction(SIGINT, &sa, nullptr);
  return g_interrupts;
}

std::atomic<int>& install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // as for SIGINT: a prompt blocked in read() returns
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGHUP, &sa, nullptr);
  return install_interrupt_handler();
}

std::string utc_timestamp() {
  const auto now = std::chrono::system_clock::now();
  const auto t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                     tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
}

CommandLog::CommandLog(const std::string& path) : out_(path, diag::OutputStream::Mode::append), path_(path) {}

CommandLog::~CommandLog() {
  if (!out_.file()) return;
  try {
    out_.commit();
  } catch (const diag::UserError&) {
    // Every line was flushed as written, and a failed write is already in error().
  }
}

void CommandLog::write(const std::string& text) {
  if (!error_.empty()) return;
  const std::string line = fmt::format("{} {}\n", utc_timestamp(), text);
  std::FILE* f = out_.file();
  if (std::fwrite(line.data(), 1, line.size(), f) != line.size() || std::fflush(f) != 0) {
    error_ = fmt::format("cannot write the log {}: {}; its lines from {} on are missing", path_, std::strerror(errno),
                         line.substr(0, line.find(' ')));
    std::clearerr(f);
  }
}

void CommandLog::event(const Event& e, const hal::MachineState& machine) {
  write(fmt::format("{} {} (machine {:.2f} min)", kind_word(e.kind), e.text, machine.clock_s / 60.0));
}

Progress::Progress(const Job& job, std::FILE* out, bool terminal, double speed, double interval_s)
    : job_(job), out_(out), terminal_(terminal), speed_(speed), interval_s_(interval_s),
      t0_(std::chrono::steady_clock::now()) {}

void Progress::set_estimate(double job_total_s, double inlay_s) {
  machine_total_s_ = job_total_s;
  inlay_s_ = inlay_s;
}

void Progress::event(const Event& e, const Executor& ex, const hal::MachineState& machine) {
  if (e.kind != Event::Kind::done || !e.step || e.step->op != wcode::Op::shuttle) return;
  if (rows_at_start_ < 0) rows_at_start_ = ex.rows_woven() - 1;
  const int done = ex.rows_woven();
  const int total = job_.rows;
  const double pct = total > 0 ? 100.0 * done / total : 100.0;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  // The job's own time (runtime::job_seconds: no interruptions, in-lays included), so that a
  // resumed run ends at its estimate, never beyond it.
  const double so_far = job_seconds(ex, machine, inlay_s_);
  const double machine_total = machine_total_s_ > 0 ? std::max(machine_total_s_, so_far) : so_far / done * total;
  const double machine_left = std::max(0.0, machine_total - so_far);
  double eta = 0;
  if (speed_ > 0)
    eta = machine_left / speed_;
  else if (done > rows_at_start_)
    eta = elapsed / (done - rows_at_start_) * (total - done);
  const std::string tail = fmt::format(" {:5.1f}%  elapsed {}  ETA {}  (machine time {:.1f} of {:.1f} min)", pct,
                                       clock_text(elapsed), clock_text(eta), so_far / 60, machine_total / 60);
  if (terminal_) {
    constexpr int width = 24;
    const int filled = total > 0 ? done * width / total : width;
    const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                            std::string(static_cast<std::size_t>(width - filled), '-');
    fmt::print(out_, "\r\033[Krow {}/{} [{}]{}", done, total, bar, tail);
    std::fflush(out_);
    drawn_ = true;
  } else {
    std::string line = fmt::format("row {}/{}{}\n", done, total, tail);
    if (printed_at_s_ < 0 || elapsed - printed_at_s_ >= interval_s_ || done >= total) {
      std::fputs(line.c_str(), out_);
      printed_at_s_ = elapsed;
      held_.clear();
    } else {
      held_ = std::move(line);
    }
  }
}

void Progress::finish() {
  if (terminal_ && drawn_) fmt::print(out_, "\n");
  drawn_ = false;
  if (!held_.empty()) std::fputs(held_.c_str(), out_);  // the last row woven, when throttled away
  held_.clear();
}

ConsoleOperator::ConsoleOperator(bool auto_continue, std::atomic<int>& interrupts, std::FILE* out, CommandLog* log,
                                 bool quiet)
    : auto_(auto_continue), interrupts_(interrupts), out_(out), log_(log), quiet_(quiet) {}

bool ConsoleOperator::ask(const std::string& question, std::string& answer) {
  const int fd = ::open("/dev/tty", O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const std::string q = "\n" + question + " ";
  if (::write(fd, q.data(), q.size()) < 0) {
    ::close(fd);
    return false;
  }
  answer.clear();
  char c = 0;
  for (;;) {
    const ssize_t n = ::read(fd, &c, 1);
    if (n == 1) {
      if (c == '\n') break;
      answer.push_back(c);
      continue;
    }
    if (n < 0 && errno == EINTR && interrupts_.load() < 2) continue;
    ::close(fd);
    return false;  // EOF, a second Ctrl-C, or a broken terminal
  }
  ::close(fd);
  return true;
}

Operator::Decision ConsoleOperator::confirm_pause(const Step& pause) {
  refusal_.clear();
  if (auto_) {
    const std::string msg = fmt::format("auto-continued (--yes) the pause at {}: {}", pause.where(), pause.message);
    if (!quiet_) fmt::print(out_, "weave: {}\n", msg);
    if (log_) log_->write(msg);
    return Decision::resume;
  }
  std::string answer;
  const std::string q = fmt::format("pause before row {} ({}): {}. Press Enter when done, or type `stop`:", pause.row,
                                    pause.where(), pause.message);
  if (!ask(q, answer)) {
    if (interrupts_.load() >= 2) {
      refusal_ = "the operator stopped the run while it waited (Ctrl-C twice, SIGTERM or SIGHUP)";
      return Decision::stop;
    }
    refusal_ = fmt::format("the pause at {} needs the operator: run on a terminal, or pass --yes to continue "
                           "automatically",
                           pause.where());
    return Decision::stop;
  }
  if (answer == "stop" || answer == "s") {
    refusal_ = "the operator stopped at the pause";
    return Decision::stop;
  }
  if (log_) log_->write(fmt::format("operator confirmed the pause at {}", pause.where()));
  return Decision::resume;
}

Operator::Decision ConsoleOperator::on_interrupt(const Step& next) {
  std::string answer;
  const std::string q = fmt::format("paused (Ctrl-C) before {}. Continue? [Enter = continue, `stop` = stop and park; "
                                    "Ctrl-C again stops]:",
                                    next.where());
  if (!ask(q, answer)) return Decision::stop;
  if (answer == "stop" || answer == "s" || answer == "q") return Decision::stop;
  if (log_) log_->write(fmt::format("operator continued after Ctrl-C before {}", next.where()));
  return Decision::resume;
}

}  // namespace weave::runtime
