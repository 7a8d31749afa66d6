// REPL commands: parsing a command line, stepping the job, status and the coloured weaving map, raw motions.
#include "weave/runtime/repl.hpp"

#include "weave/diag/suggest.hpp"

#include <algorithm>
#include <charconv>
#include <poll.h>
#include <sstream>
#include <unistd.h>

#include <fmt/core.h>

#include "weave/hal/backends.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/runtime/report.hpp"

namespace weave::runtime {

/// In the REPL a W-code pause stops stepping once (the message is shown); the operator's
/// next step/run is the confirmation. Ctrl-C pauses at the next row boundary.
struct Repl::RowOperator final : Operator {
  const Step* announced = nullptr;
  std::FILE* out = nullptr;
  Decision confirm_pause(const Step& pause) override {
    if (announced == &pause) return Decision::resume;
    announced = &pause;
    fmt::print(out, "pause before row {} ({}): {}\n  (step or run continues)\n", pause.row, pause.where(), pause.message);
    return Decision::pause;
  }
  Decision on_interrupt(const Step&) override { return Decision::pause; }
};

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

std::optional<int> parse_int(const std::string& s) {
  int v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

const char* kHelp =
    "commands:\n"
    "  step [n]            weave the next n rows of the job (default 1)\n"
    "  run                 weave to the end of the job or its next pause (Ctrl-C pauses at the next row)\n"
    "  pause               type it while a run is going (or press Ctrl-C): pause at the next row\n"
    "  status              `row: K/N` (K rows woven of N), then the machine state\n"
    "  show                the weaving map around the current row\n"
    "  goto ROW            simulator only: put the machine in the state before row ROW\n"
    "  lift BITS           raw B: platform down, set solenoids to BITS, platform up\n"
    "  release BITS        raw C: release the warps whose bit is 1 by one stitch height\n"
    "  shuttle left|right  raw D: weave one row with the shuttle travelling to that side\n"
    "  home                raw A: reset a fault and home the machine\n"
    "  park                park the machine (reed back, clamp pressing, platform down)\n"
    "  estop               emergency stop: the machine refuses motion until `home`\n"
    "  help                this list\n"
    "  quit, exit          leave (Ctrl-D too)\n";

}  // namespace

const std::vector<std::string_view>& Repl::commands() {
  static const std::vector<std::string_view> names{"step", "run",     "pause",   "status", "show", "goto",  "lift",
                                                   "release", "shuttle", "home", "park",   "estop", "help", "quit",
                                                   "exit"};
  return names;
}

std::vector<std::string_view> Repl::arguments(std::string_view command) {
  if (command == "shuttle") return {"left", "right"};
  return {};
}

Repl::Repl(std::optional<Job> job, hal::Machine& machine, std::FILE* out, std::FILE* err, bool color)
    : job_(std::move(job)), machine_(machine), out_(out), err_(err), color_(color),
      operator_(std::make_unique<RowOperator>()) {
  operator_->out = out_;
  ex_ = std::make_unique<Executor>(job_ ? *job_ : empty_, machine_, nullptr, operator_.get());
}

Repl::~Repl() = default;

void Repl::set_interrupts(std::atomic<int>* counter) {
  interrupts_ = counter;
  ex_->interrupts = counter;
  ex_->at_safe_point = [this] {
    if (poll_terminal_) poll_input();
  };
}

void Repl::poll_input() {
  // Between el_gets() calls the terminal is back in canonical mode, so a typed line
  // arrives whole; read it without blocking the run.
  pollfd p{STDIN_FILENO, POLLIN, 0};
  while (::poll(&p, 1, 0) == 1 && (p.revents & POLLIN)) {
    char buf[256];
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf - 1);
    if (n <= 0) return;
    const auto words = split(std::string(buf, static_cast<std::size_t>(n)));
    if (words.empty()) continue;
    if (words[0] == "pause") {
      if (interrupts_) interrupts_->fetch_add(1);
    } else if (words[0] == "status") {
      status();
    } else if (words[0] == "estop") {
      machine_.estop();
      fmt::print(out_, "emergency stop requested\n");
    } else {
      fmt::print(out_, "busy weaving: type `pause` (or Ctrl-C) first\n");
    }
    std::fflush(out_);
  }
}

bool Repl::execute(const std::string& line) {
  const auto words = split(line);
  if (words.empty() || words[0][0] == '#') return true;
  try {
    return dispatch(words);
  } catch (const diag::UserError& e) {
    ++failures_;
    fmt::print(err_, "{}", e.diagnostics().str());
    std::fflush(err_);
  }
  return true;
}

hal::WarpBits Repl::parse_bits(const std::string& word) const {
  hal::WarpBits bits;
  for (char c : word) {
    if (c != '0' && c != '1') throw diag::UserError(fmt::format("`{}`: BITS is a string of 0 and 1, warp 1 first", word));
    bits.push_back(c == '1' ? 1 : 0);
  }
  // With a job, raw bits name every warp of it: exactly the job's width. Without one, at
  // most the machine's (the warps not named stay down / held).
  if (job_ && job_->warps > 0 && static_cast<int>(bits.size()) != job_->warps)
    throw diag::UserError(fmt::format("`{}` has {} bits but the job is {} warps wide: give one bit per warp, warp 1 "
                                      "first",
                                      word, bits.size(), job_->warps));
  if (static_cast<int>(bits.size()) > machine_.profile().warps)
    throw diag::UserError(fmt::format("`{}` has {} bits but the machine has {} warps", word, bits.size(),
                                      machine_.profile().warps));
  return bits;
}

std::vector<hal::Motion> Repl::raw_row(hal::Side to) const {
  const int warps = job_ && job_->warps > 0 ? job_->warps : machine_.profile().warps;
  const double weft = warps * machine_.profile().stitch_width_mm;
  using hal::Motion;
  return {Motion::make_reed(hal::ReedPos::near_heddle), Motion::make_shuttle(to, weft),
          Motion::make_reed(hal::ReedPos::middle),      Motion::make_limiters(true),
          Motion::make_blade(true),                     Motion::make_clamp(false),
          Motion::make_reed(hal::ReedPos::under_clamp), Motion::make_clamp(true),
          Motion::make_blade(false),                    Motion::make_limiters(false),
          Motion::make_reed(hal::ReedPos::near_heddle)};
}

bool Repl::dispatch(const std::vector<std::string>& w) {
  const std::string& cmd = w[0];
  auto arity = [&](std::size_t lo, std::size_t hi, const char* usage) {
    if (w.size() - 1 < lo || w.size() - 1 > hi) throw diag::UserError(fmt::format("usage: {}", usage));
  };
  auto need_job = [&] {
    if (!job_) throw diag::UserError("no job loaded: start the REPL with a W-code file (weave repl FILE.wcode)");
  };
  if (cmd == "quit" || cmd == "exit") return false;
  if (cmd == "help") {
    fmt::print(out_, "{}", kHelp);
  } else if (cmd == "step") {
    arity(0, 1, "step [n]");
    need_job();
    int n = 1;
    if (w.size() == 2) {
      auto v = parse_int(w[1]);
      if (!v || *v < 1) throw diag::UserError(fmt::format("step {}: n must be a positive number of rows", w[1]));
      n = *v;
    }
    advance(n);
  } else if (cmd == "run") {
    arity(0, 0, "run");
    need_job();
    advance(-1);
  } else if (cmd == "pause") {
    fmt::print(out_, "nothing is running: type `pause` (or press Ctrl-C) during a run to pause at the next row; step "
                     "or run continues\n");
  } else if (cmd == "status") {
    status();
  } else if (cmd == "show") {
    need_job();
    show();
  } else if (cmd == "goto") {
    arity(1, 1, "goto ROW");
    need_job();
    auto row = parse_int(w[1]);
    if (!row || *row < 1 || *row > job_->rows + 1)
      throw diag::UserError(fmt::format("goto {}: ROW must be 1..{}", w[1], job_->rows + 1));
    go_to(*row);
  } else if (cmd == "lift") {
    arity(1, 1, "lift BITS");
    const auto bits = parse_bits(w[1]);
    ex_->operator_motions({hal::Motion::make_platform(hal::Platform::down), hal::Motion::make_solenoids(bits),
                           hal::Motion::make_platform(hal::Platform::up)},
                          "lift " + w[1]);
    fmt::print(out_, "lifted {}\n", w[1]);
  } else if (cmd == "release") {
    arity(1, 1, "release BITS");
    const auto bits = parse_bits(w[1]);
    const double sh = job_ ? job_->stitch_height_mm : machine_.profile().stitch_height_mm;
    ex_->operator_motions({hal::Motion::make_release(bits, sh)}, "release " + w[1]);
    fmt::print(out_, "released {} by {}\n", diag::count(hal::count_selected(bits), "warp"), diag::mm(sh));
  } else if (cmd == "shuttle") {
    arity(1, 1, "shuttle left|right");
    if (w[1] != "left" && w[1] != "right") throw diag::UserError("usage: shuttle left|right");
    ex_->operator_motions(raw_row(w[1] == "left" ? hal::Side::left : hal::Side::right), "shuttle " + w[1]);
    fmt::print(out_, "wove one row, shuttle now on the {}\n", w[1]);
  } else if (cmd == "home") {
    arity(0, 0, "home");
    hal::Side side = machine_.state().shuttle;
    if (job_ && ex_->position() == 0)
      for (const auto& s : job_->steps)
        if (s.op == wcode::Op::init && s.motions.size() == 2) side = s.motions[1].side;
    // Reset only clears a fault (and with it the accounting, as W-code A does); homing a
    // working machine keeps its thread and time accounting.
    std::vector<hal::Motion> motions;
    if (machine_.faulted()) motions.push_back(hal::Motion::make_reset());
    motions.push_back(hal::Motion::make_home(side));
    ex_->operator_motions(motions, "home");
    fmt::print(out_, "homed (shuttle on the {})\n", hal::name(side));
  } else if (cmd == "park") {
    arity(0, 0, "park");
    ex_->operator_motions({hal::Motion::make_park()}, "park");
    fmt::print(out_, "parked\n");
  } else if (cmd == "estop") {
    machine_.estop();
    fmt::print(out_, "emergency stop: the machine refuses motion until `home`\n");
  } else {
    std::string known;
    std::vector<std::string> names;
    for (auto c : commands()) {
      known += fmt::format("{}{}", known.empty() ? "" : " ", c);
      names.emplace_back(c);
    }
    const std::string near = diag::did_you_mean(cmd, names);
    throw diag::UserError(fmt::format("unknown command `{}`{} (commands: {}; `help` explains them)", cmd,
                                      near.empty() ? std::string() : fmt::format(": did you mean `{}`?", near), known));
  }
  std::fflush(out_);
  return true;
}

void Repl::advance(int rows) {
  if (ex_->finished()) {
    fmt::print(out_, "the job is complete ({} rows); `goto ROW` to weave again on the simulator\n", job_->rows);
    return;
  }
  const int before = ex_->rows_woven();
  const auto outcome = ex_->run(rows);
  if (outcome == Executor::Outcome::stopped) fmt::print(out_, "stopped: {}\n", ex_->stop_reason());
  if (outcome == Executor::Outcome::paused && operator_->announced != &job_->steps[ex_->position()])
    fmt::print(out_, "paused before row {}\n", ex_->rows_woven() + 1);
  fmt::print(out_, "wove {} row(s): row {}/{}{}\n", ex_->rows_woven() - before, ex_->rows_woven(), job_->rows,
             ex_->finished() ? " (job complete)" : "");
}

void Repl::status() {
  const int total = job_ ? job_->rows : 0;
  fmt::print(out_, "row: {}/{}\n", ex_->rows_woven(), total);
  const hal::MachineState s = machine_.state();
  fmt::print(out_, "  backend {} (machine `{}`, {} warps)\n", machine_.backend_name(), machine_.profile().name, s.warps);
  fmt::print(out_, "  homed {}  faulted {}{}\n", s.homed ? "yes" : "no", machine_.faulted() ? "yes" : "no",
             s.faulted ? " (" + s.fault + ")" : (machine_.faulted() ? " (emergency stop)" : ""));
  const int shown = job_ && job_->warps > 0 ? job_->warps : s.warps;
  fmt::print(out_, "  platform {}  lifted {}\n", hal::name(s.platform),
             hal::bits_text(hal::WarpBits(s.lifted.begin(), s.lifted.begin() + std::min<int>(shown, s.warps))));
  fmt::print(out_, "  reed {}  middle blade {}  limiters {}  clamp {}  shuttle {}\n", hal::name(s.reed),
             s.blade_holding ? "holding" : "released", s.limiters_closed ? "closed" : "open",
             s.clamp_pressing ? "pressing" : "lifted", hal::name(s.shuttle));
  double warp_total = 0;
  for (double v : s.paid_out_mm) warp_total += v;
  fmt::print(out_, "  machine time {} min  warp paid out {}  weft {}  beat-ups {}\n", diag::number(s.clock_s / 60, 1),
             diag::mm(warp_total), diag::mm(s.weft_mm), s.beatups);
  if (job_) {
    // The job's time as compile, check and run count it (runtime::estimated_minutes, in-lays included).
    std::string of_total;
    try {
      of_total = " of " + diag::number(dry_run(*job_, machine_.profile()).estimated_minutes, 1);
    } catch (const diag::UserError&) {
      // A job the dry run refuses has no total; the job time so far is still shown.
    }
    fmt::print(out_, "  job time {}{} min (in-lays included)\n", diag::number(estimated_minutes(*ex_, machine_), 1), of_total);
    if (ex_->finished())
      fmt::print(out_, "  next: nothing (job complete)\n");
    else
      fmt::print(out_, "  next: {}\n", job_->steps[ex_->position()].where());
  }
}

void Repl::show() {
  struct Row {
    std::string lift;
    std::vector<int> releases;  // per warp, the row's C lines with its bit 1
    std::string dir;
  };
  std::vector<Row> rows(static_cast<std::size_t>(job_->rows) + 1);
  for (const auto& s : job_->steps) {
    if (s.kind != Step::Kind::command || s.row < 1 || s.row > job_->rows) continue;
    auto& r = rows[static_cast<std::size_t>(s.row)];
    if (s.op == wcode::Op::lift) r.lift = s.text.substr(1);
    if (s.op == wcode::Op::release) {
      r.releases.resize(s.text.size() - 1, 0);
      for (std::size_t w = 1; w < s.text.size(); ++w) r.releases[w - 1] += s.text[w] == '1';
    }
    if (s.op == wcode::Op::shuttle) r.dir = s.text == "D0" ? "->" : "<-";
  }
  const int current = std::min(ex_->rows_woven() + 1, job_->rows);
  const int lo = std::max(1, current - 3);
  const int hi = std::min(job_->rows, current + 3);
  fmt::print(out_, "weaving map rows {}..{} (row 1 at the bottom; > marks the next row):\n", lo, hi);
  for (int r = hi; r >= lo; --r) {
    const Row& row = rows[static_cast<std::size_t>(r)];
    std::string cells;
    for (std::size_t w = 0; w < row.lift.size(); ++w) {
      const bool up = row.lift[w] == '1';
      // The paper's colours (Sec. 4.2): magenta = released and up, green = released and down,
      // blue = held and down; yellow marks the unusual held-and-up. Released by any of the row's
      // C lines; a warp the row releases k > 1 stitch heights (it repeats C) shows k.
      const int k = w < row.releases.size() ? row.releases[w] : 0;
      const bool rel = k > 0;
      const char ch = k > 1 ? static_cast<char>('0' + std::min(k, 9)) : up ? (rel ? '^' : '!') : (rel ? '.' : '#');
      if (color_) {
        const int bg = up ? (rel ? 45 : 43) : (rel ? 42 : 44);
        cells += fmt::format("\033[{};30m{}\033[0m", bg, ch);
      } else {
        cells.push_back(ch);
      }
    }
    const char* mark = r == ex_->rows_woven() + 1 ? ">" : " ";
    fmt::print(out_, "{} {:4} {} {}{}\n", mark, r, row.dir, cells, r <= ex_->rows_woven() ? "  (woven)" : "");
  }
  fmt::print(out_, "legend: ^ lifted+released (magenta)  . down+released (green)  # down+held (blue)  ! lifted+held\n");
}

void Repl::go_to(int row) {
  if (!machine_.can_restore())
    throw diag::UserError(fmt::format("goto needs the simulator backend (this is `{}`)", machine_.backend_name()));
  AlwaysResume yes;
  const auto replay = hal::open_backend("replay", machine_.profile(), {});
  Executor ex(*job_, *replay, nullptr, &yes);
  ex.run(row - 1);
  machine_.restore(replay->state());
  ex_->seek(ex.position());
  operator_->announced = nullptr;
  fmt::print(out_, "machine set to the state before row {} (row {}/{} woven)\n", row, ex_->rows_woven(), job_->rows);
}

}  // namespace weave::runtime
