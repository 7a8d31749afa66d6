// The interpreter loop: checks, motions, commits, journal records, safe points, resume.
#include "weave/runtime/executor.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include <fmt/core.h>

#include "weave/diag/numbers.hpp"
#include "weave/hal/fault.hpp"
#include "weave/hal/motion.hpp"

namespace weave::runtime {

namespace {

/// Where the host's model and the machine's report disagree on the physical state.
std::optional<std::string> divergence(const hal::MachineState& host, const hal::MachineState& m) {
  if (host.platform != m.platform) return fmt::format("platform {} (expected {})", hal::name(m.platform), hal::name(host.platform));
  if (host.lifted != m.lifted) return fmt::format("lifted hooks {} (expected {})", hal::bits_text(m.lifted), hal::bits_text(host.lifted));
  if (host.reed != m.reed) return fmt::format("reed at {} (expected {})", hal::name(m.reed), hal::name(host.reed));
  if (host.blade_holding != m.blade_holding) return std::string("middle blade state differs");
  if (host.limiters_closed != m.limiters_closed) return std::string("limiter state differs");
  if (host.clamp_pressing != m.clamp_pressing) return std::string("clamp state differs");
  if (host.shuttle != m.shuttle) return fmt::format("shuttle on the {} (expected {})", hal::name(m.shuttle), hal::name(host.shuttle));
  for (std::size_t i = 0; i < host.paid_out_mm.size() && i < m.paid_out_mm.size(); ++i)
    if (std::fabs(host.paid_out_mm[i] - m.paid_out_mm[i]) > 1e-6)
      return fmt::format("warp {} paid out {} (expected {})", i + 1, diag::mm(m.paid_out_mm[i]), diag::mm(host.paid_out_mm[i]));
  return std::nullopt;
}

}  // namespace

Executor::KillPoint Executor::KillPoint::from_environment() {
  KillPoint k;
  const char* v = std::getenv("WEAVE_TEST_KILL");
  if (!v) return k;
  const char* colon = std::strchr(v, ':');
  if (!colon) return k;
  const std::string where(v, colon);
  char* end = nullptr;
  const long n = std::strtol(colon + 1, &end, 10);
  if (*end != '\0' || n < 1) return k;
  if (where == "perform") k.at = At::perform;
  else if (where == "commit") k.at = At::commit;
  else return k;
  k.motion = n;
  return k;
}

void Executor::KillPoint::reached(At point, long motion_count) const {
  if (point == at && motion_count == motion) ::raise(SIGKILL);
}

Executor::Executor(const Job& job, hal::Machine& machine, Journal* journal, Operator* op, Observer observer)
    : job_(job), machine_(machine), journal_(journal), operator_(op), observer_(std::move(observer)),
      model_(machine.state()), kill_(KillPoint::from_environment()) {}

void Executor::emit(Event::Kind kind, const Step* step, std::string text) {
  if (observer_) observer_(Event{kind, step, std::move(text)});
}

void Executor::check(const Step* step, const hal::Motion& m, const std::string& where) {
  std::optional<std::string> why = hal::refusal(model_, m);
  if (!why && step && step->op == wcode::Op::shuttle && m.kind == hal::Motion::Kind::shuttle && shed_row_ != step->row)
    why = "no shed was formed for this row: a B command must come before D";
  if (!why) return;
  const std::string msg = fmt::format("cannot start `{}`: {}; stopped safely before moving", hal::describe(m), *why);
  emit(Event::Kind::violation, step, where + ": " + msg);
  if (step) throw job_error(job_, *step, msg);
  throw diag::UserError(where + ": " + msg);
}

void Executor::move(const Step* step, const hal::Motion& m, const hal::MotionTag& tag, const std::string& where) {
  check(step, m, where);
  machine_.tag_next(tag);
  try {
    hal::perform(machine_, m);
  } catch (const hal::Fault& f) {
    const std::string msg = fmt::format("machine fault during `{}`: {}; the machine refuses motion until it is reset "
                                        "and homed",
                                        hal::describe(m), f.what());
    emit(Event::Kind::fault, step, where + ": " + msg);
    model_ = machine_.state();
    if (step) throw job_error(job_, *step, msg);
    throw diag::UserError(where + ": " + msg);
  }
  ++motions_;
  kill_.reached(KillPoint::At::perform, motions_);
  model_ = hal::apply(std::move(model_), m);
  const hal::MachineState reported = machine_.state();
  if (auto d = divergence(model_, reported)) {
    machine_.estop();
    const std::string msg = fmt::format("after `{}` the machine reports {}: emergency stop", hal::describe(m), *d);
    emit(Event::Kind::fault, step, where + ": " + msg);
    model_ = machine_.state();
    if (step) throw job_error(job_, *step, msg);
    throw diag::UserError(where + ": " + msg);
  }
  // Counters and clock come from the machine: it is the authority on what it did.
  model_ = reported;
  machine_.commit(tag);
  model_.last = tag;
  kill_.reached(KillPoint::At::commit, motions_);
}

void Executor::execute(const Step& step, std::size_t from_motion) {
  if (journal_ && !resume_begun_) journal_->begin(step.stmt);
  resume_begun_ = false;
  emit(Event::Kind::begin, &step, step.where());
  for (std::size_t i = from_motion; i < step.motions.size(); ++i)
    move(&step, step.motions[i], hal::MotionTag{static_cast<std::int64_t>(step.stmt), static_cast<int>(i)},
         step.where());
  if (step.op == wcode::Op::init) {
    // Homing is confirmed by the sensors, not only by the controller's word.
    const hal::Sensors& s = machine_.sensors();
    const bool ok = s.read(hal::Sensor::platform_top) && s.read(hal::Sensor::reed_home) &&
                    s.read(hal::Sensor::clamp_down) && !s.read(hal::Sensor::limiters_closed);
    if (!ok) {
      machine_.estop();
      throw job_error(job_, step, "homing finished but the position sensors disagree (platform top, reed home, clamp "
                                  "down, limiters open expected): check the machine");
    }
  }
  if (step.op == wcode::Op::lift) shed_row_ = step.row;
  if (step.op == wcode::Op::shuttle) {
    ++rows_;
    shed_row_ = -1;
  }
  if (journal_) journal_->done(step.stmt);
  emit(Event::Kind::done, &step, step.where());
}

void Executor::stop_and_park(const std::string& why) {
  stop_reason_ = why;
  if (!machine_.faulted() && model_.homed) {
    // The park of a stop is not job time: accounted (and journaled) as interruption.
    const double t0 = machine_.state().clock_s;
    move(nullptr, hal::Motion::make_park(), hal::MotionTag{}, "stop");
    const double dt = machine_.state().clock_s - t0;
    interruption_s_ += dt;
    if (journal_ && dt > 0) journal_->interruption(dt);
  }
  emit(Event::Kind::stop, pos_ < job_.steps.size() ? &job_.steps[pos_] : nullptr, why);
}

Executor::Outcome Executor::run(int max_rows) {
  int woven_here = 0;
  while (pos_ < job_.steps.size()) {
    const Step& step = job_.steps[pos_];
    const bool at_rest = step.safe_point() && resume_motion_ == 0 && !resume_begun_;
    if (at_rest && at_safe_point) at_safe_point();
    if (at_rest && interrupts && interrupts->load() > 0) {
      auto decision = Operator::Decision::stop;
      if (interrupts->load() < 2 && operator_) decision = operator_->on_interrupt(step);
      if (interrupts->load() >= 2) decision = Operator::Decision::stop;  // Ctrl-C again while asking
      interrupts->store(0);
      if (decision == Operator::Decision::stop) {
        stop_and_park(fmt::format("stopped by the operator before {}", step.where()));
        return Outcome::stopped;
      }
      if (decision == Operator::Decision::pause) return Outcome::paused;
    }
    if (at_rest && max_rows >= 0 && woven_here >= max_rows) return Outcome::rows_reached;
    if (step.kind == Step::Kind::pause) {
      emit(Event::Kind::pause, &step, fmt::format("{}: {}", step.where(), step.message));
      const auto decision = operator_ ? operator_->confirm_pause(step) : Operator::Decision::stop;
      if (decision == Operator::Decision::pause) return Outcome::paused;
      if (decision == Operator::Decision::stop) {
        stop_and_park(fmt::format("stopped at the pause on line {} ({})", step.line, step.message));
        return Outcome::stopped;
      }
      if (journal_) journal_->ack(step.stmt);
      ++pos_;
      continue;
    }
    const std::size_t from = resume_motion_;
    resume_motion_ = 0;
    const int before = rows_;
    execute(step, from);
    woven_here += rows_ - before;
    ++pos_;
  }
  return Outcome::finished;
}

void Executor::operator_motions(const std::vector<hal::Motion>& motions, const std::string& what) {
  for (const auto& m : motions) move(nullptr, m, hal::MotionTag{}, what);
}

void Executor::seek(std::size_t step_index) {
  pos_ = step_index;
  resume_motion_ = 0;
  resume_begun_ = false;
  rows_ = 0;
  shed_row_ = -1;
  for (std::size_t i = 0; i < step_index && i < job_.steps.size(); ++i)
    if (job_.steps[i].kind == Step::Kind::command && job_.steps[i].op == wcode::Op::shuttle) ++rows_;
  model_ = machine_.state();
}

hal::MachineState Executor::replay_done(std::size_t pos, int& rows, int& shed) const {
  hal::MachineState s = hal::MachineState::power_up(machine_.state().warps);
  rows = 0;
  shed = -1;
  for (std::size_t i = 0; i < pos && i < job_.steps.size(); ++i) {
    const Step& st = job_.steps[i];
    if (st.kind != Step::Kind::command) continue;
    for (const auto& m : st.motions) {
      const double dt = hal::clock_advance_s(s, m, machine_.profile());
      s = hal::apply(std::move(s), m);
      s.clock_s += dt;
    }
    if (st.op == wcode::Op::shuttle) {
      ++rows;
      shed = -1;
    }
    if (st.op == wcode::Op::lift) shed = st.row;
  }
  return s;
}

bool Executor::recover_after_reset(const JournalContents& c, const ResumeOptions& options, std::size_t pos, int rows,
                                   const hal::MachineState& done, std::int64_t last_done_cmd,
                                   hal::MachineState& reported) {
  auto refuse = [&](const std::string& why) {
    return diag::UserError(fmt::format("cannot resume from journal {}: {}",
                                       journal_ ? journal_->path() : std::string("?"), why));
  };
  // Nothing done yet (the reset came during A): A resets and homes the machine anyway.
  if (pos == 0) return false;
  const std::string boot = machine_.boot_id();
  // A journal from before boot ids were recorded: a controller that lost its home has been reset.
  const bool was_reset =
      !boot.empty() && (c.boot_id.empty() ? !reported.homed && reported.motions == 0 : boot != c.boot_id);
  const std::string next = pos < job_.steps.size() ? job_.steps[pos].where() : std::string("the end of the job");
  if (!was_reset) {
    if (options.after_reset)
      throw refuse(boot.empty()
                       ? fmt::format("--after-reset is for a machine whose controller was reset, and the `{}` "
                                     "backend has no controller session to compare; resume without --after-reset",
                                     machine_.backend_name())
                       : fmt::format("--after-reset: the machine was not reset since the job last ran on it (boot id "
                                     "{}, the journal's {}); resume without --after-reset",
                                     boot, c.boot_id.empty() ? std::string("none") : c.boot_id));
    return false;
  }
  if (!options.after_reset) {
    const std::string command = options.after_reset_command.empty()
                                    ? std::string("weave run ... --resume --after-reset")
                                    : options.after_reset_command;
    throw refuse(fmt::format(
        "the machine's controller was reset since the job last ran on it (boot id {}, the journal's {}): it lost the "
        "machine's position and its thread counts. {} of {} rows are woven{}. Check the machine: the warps threaded "
        "and tensioned, the woven fabric held in the clamp, the shuttle's weft, nothing in the reed's way; then "
        "continue with:\n  {}\nwhich resets and homes the machine, gives it the journal's counts and goes on with "
        "{}{}",
        boot, c.boot_id.empty() ? std::string("none recorded") : c.boot_id, rows, job_.rows,
        c.in_flight ? fmt::format(" ({} was in flight)", job_.steps[pos].where()) : std::string(), command, next,
        c.in_flight ? " (done again from its first motion)" : ""));
  }
  // Re-home: the clock the machine counts for it is interruption time, as a stop's park is.
  model_ = reported;
  const hal::Side side = done.homed ? done.shuttle : hal::Side::left;
  move(nullptr, hal::Motion::make_reset(), hal::MotionTag{}, "recovery after a reset");
  move(nullptr, hal::Motion::make_home(side), hal::MotionTag{}, "recovery after a reset");
  const double rehome_s = machine_.state().clock_s;
  hal::MachineState counts = done;
  counts.clock_s = done.clock_s + c.interruption_s + rehome_s;
  counts.last = hal::MotionTag{};
  if (last_done_cmd >= 0)
    for (const Step& s : job_.steps)
      if (static_cast<std::int64_t>(s.stmt) == last_done_cmd && !s.motions.empty())
        counts.last = hal::MotionTag{last_done_cmd, static_cast<int>(s.motions.size()) - 1};
  try {
    machine_.adopt_counts(counts);
  } catch (const hal::Fault& f) {
    throw refuse(fmt::format("the machine did not take over the journal's counts: {}", f.what()));
  }
  if (journal_) {
    if (c.in_flight) journal_->lost(*c.in_flight);
    journal_->interruption(rehome_s);
  }
  reported = machine_.state();
  model_ = reported;
  if (reported.travels != done.travels || std::fabs(reported.clock_s - counts.clock_s) > 1e-5)
    throw refuse(fmt::format("the machine reports {} and {:.6f} s after taking over the journal's {} and {:.6f} s",
                             diag::count(reported.travels, "shuttle travel"), reported.clock_s,
                             diag::count(done.travels, "shuttle travel"), counts.clock_s));
  rehome_s_ = rehome_s;
  return true;
}

void Executor::resume(const JournalContents& c, const ResumeOptions& options) {
  auto refuse = [&](const std::string& why) {
    return diag::UserError(fmt::format("cannot resume from journal {}: {}",
                                       journal_ ? journal_->path() : std::string("?"), why));
  };
  if (c.unstarted) {
    resume_ = ResumeInfo{};
    resume_.resumed = true;
    resume_.torn_tail = c.torn_tail;
    emit(Event::Kind::resume, job_.steps.empty() ? nullptr : &job_.steps[0], "the journal was cut before the job began: starting it");
    return;
  }
  if (c.steps != job_.steps.size())
    throw refuse(fmt::format("it records a job of {} steps, this one has {}", c.steps, job_.steps.size()));
  std::size_t pos = 0;
  while (pos < job_.steps.size() && c.done.count(job_.steps[pos].stmt)) ++pos;
  for (std::size_t i = pos; i < job_.steps.size(); ++i)
    if (c.done.count(job_.steps[i].stmt))
      throw refuse(fmt::format("it records {} as done but not the earlier {}", job_.steps[i].where(),
                               job_.steps[pos].where()));
  if (c.done.size() != pos) throw refuse("it records statements that are not steps of this job");
  if (c.in_flight && (pos >= job_.steps.size() || job_.steps[pos].stmt != *c.in_flight))
    throw refuse(fmt::format("statement {} is in flight but the next step is another", *c.in_flight));

  hal::MachineState reported = machine_.state();
  std::size_t from = 0;
  resume_ = ResumeInfo{};
  resume_.resumed = true;
  resume_.sessions = c.starts;
  resume_.steps_already_done = pos;
  resume_.torn_tail = c.torn_tail;
  std::int64_t last_done_cmd = -1;
  for (std::size_t i = 0; i < pos; ++i)
    if (job_.steps[i].kind == Step::Kind::command) last_done_cmd = static_cast<std::int64_t>(job_.steps[i].stmt);
  int rows = 0;
  int shed = -1;
  const hal::MachineState done_replay = replay_done(pos, rows, shed);
  const bool recovered = recover_after_reset(c, options, pos, rows, done_replay, last_done_cmd, reported);
  std::optional<std::size_t> in_flight = c.in_flight;
  if (recovered && in_flight) {
    resume_.in_flight = pos;
    resume_.in_flight_action = "redone";
    in_flight.reset();  // `lost` is journaled: the command begins again
  } else if (in_flight) {
    const Step& s = job_.steps[pos];
    const auto k = static_cast<std::int64_t>(*c.in_flight);
    if (reported.last.stmt == k) {
      from = static_cast<std::size_t>(reported.last.motion) + 1;
      resume_.in_flight_action = from >= s.motions.size() ? "completed" : "finished";
    } else if (reported.last.stmt < k) {
      from = 0;
      resume_.in_flight_action = "redone";
    } else {
      throw refuse(fmt::format("the machine reports a motion of statement {}, beyond the in-flight {}",
                               reported.last.stmt, k));
    }
    resume_.in_flight = pos;
    resume_.in_flight_motions_done = static_cast<int>(from);
  } else if (reported.last.stmt > last_done_cmd) {
    throw refuse(fmt::format("the machine reports a motion of statement {} that the journal never began",
                             reported.last.stmt));
  }

  // Replay what the journal says happened and compare the thread accounting with the
  // machine's: a state file from another run must not be silently continued.
  hal::MachineState replay = done_replay;
  if (pos < job_.steps.size() && job_.steps[pos].kind == Step::Kind::command) {
    const Step& s = job_.steps[pos];
    for (std::size_t k = 0; k < from; ++k) replay = hal::apply(std::move(replay), s.motions[k]);
    if (s.op == wcode::Op::lift && from == s.motions.size()) shed = s.row;
  }
  if (pos > 0) {
    for (std::size_t w = 0; w < replay.paid_out_mm.size() && w < reported.paid_out_mm.size(); ++w)
      if (std::fabs(replay.paid_out_mm[w] - reported.paid_out_mm[w]) > 1e-6)
        throw refuse(fmt::format("the machine has paid out {} of warp {} but the journal implies {}: the "
                                 "machine state does not belong to this job",
                                 diag::mm(reported.paid_out_mm[w]), w + 1, diag::mm(replay.paid_out_mm[w])));
    if (std::fabs(replay.weft_mm - reported.weft_mm) > 1e-6 || replay.beatups != reported.beatups)
      throw refuse(fmt::format("the machine has paid out {} of weft in {} but the journal implies {} "
                               "in {}: the machine state does not belong to this job",
                               diag::mm(reported.weft_mm), diag::count(reported.beatups, "beat-up"),
                               diag::mm(replay.weft_mm), replay.beatups));
    if (replay.travels != reported.travels)
      throw refuse(fmt::format("the machine counts {} but the journal implies {}: the machine state does not belong "
                               "to this job",
                               diag::count(reported.travels, "shuttle travel"), replay.travels));
    // The machine's clock only runs forward: it holds at least the job time the journal's steps took.
    if (reported.clock_s + 1e-3 < done_replay.clock_s)
      throw refuse(fmt::format("the machine's clock says {} s of machine time, less than the {} s the journal's "
                               "steps take: the machine state does not belong to this job",
                               diag::number(reported.clock_s), diag::number(done_replay.clock_s)));
  }
  interruption_s_ = c.interruption_s + rehome_s_;
  model_ = reported;
  if (!in_flight && pos > 0 && reported.homed && !machine_.faulted() &&
      (reported.platform != replay.platform || reported.solenoids != replay.solenoids)) {
    // Stopped at a safe point and parked: put the machine back in the pose the job left it
    // in (solenoids, platform), so the rest of the job takes exactly the machine time it
    // would have; the restoring is interruption time.
    const double t0 = machine_.state().clock_s;
    std::vector<hal::Motion> restore;
    if (reported.solenoids != replay.solenoids) {
      if (reported.platform != hal::Platform::down) restore.push_back(hal::Motion::make_platform(hal::Platform::down));
      restore.push_back(hal::Motion::make_solenoids(hal::WarpBits(replay.solenoids.begin(), replay.solenoids.end())));
    }
    if (replay.platform != hal::Platform::down || reported.platform != replay.platform)
      restore.push_back(hal::Motion::make_platform(replay.platform));
    for (const auto& m : restore) move(nullptr, m, hal::MotionTag{}, "resume");
    const double dt = machine_.state().clock_s - t0;
    interruption_s_ += dt;
    if (journal_ && dt > 0) journal_->interruption(dt);
  }
  if (recovered) {
    if (auto d = divergence(replay, machine_.state()))
      throw refuse(fmt::format("after homing it again the machine reports {}: it cannot be put back in the pose "
                               "the job left it in",
                               *d));
    resume_.after_reset = true;
  }
  pos_ = pos;
  resume_motion_ = from;
  resume_begun_ = in_flight.has_value();
  rows_ = rows;
  shed_row_ = shed;
  resume_.rows_already_woven = rows;
  model_ = machine_.state();  // after the restoring, if there was one
  std::string text = fmt::format("resumed after {} of {} steps ({} rows woven)", pos, job_.steps.size(), rows);
  if (recovered)
    text += fmt::format("; the machine was reset, homed again and given the journal's counts{}",
                        c.in_flight ? fmt::format(": {} is done again", job_.steps[pos].where()) : std::string());
  else if (c.in_flight)
    text += fmt::format("; {} was in flight with {} of {} motions done: {}", job_.steps[pos].where(), from,
                        job_.steps[pos].motions.size(), resume_.in_flight_action);
  emit(Event::Kind::resume, pos < job_.steps.size() ? &job_.steps[pos] : nullptr, text);
}

}  // namespace weave::runtime
