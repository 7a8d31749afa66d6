// Test helper: W-code Programs built in code (no text reader involved) and a motion-recording backend.
#pragma once

#include <string>
#include <vector>

#include "weave/hal/motion.hpp"
#include "weave/hal/sim.hpp"
#include "weave/wcode/program.hpp"

namespace weave::test {

/// Appends statements in order; lines are numbered 1, 2, ... as if read from a file.
class ProgramBuilder {
public:
  ProgramBuilder& A() { return ins(wcode::Op::init, {}, 0); }
  ProgramBuilder& B(const std::string& bits) { return ins(wcode::Op::lift, bits, 0); }
  ProgramBuilder& C(const std::string& bits) { return ins(wcode::Op::release, bits, 0); }
  ProgramBuilder& D(int dir) { return ins(wcode::Op::shuttle, {}, dir); }
  ProgramBuilder& E() { return ins(wcode::Op::end, {}, 0); }
  ProgramBuilder& directive(std::string name, std::vector<std::pair<std::string, std::string>> args) {
    p_.statements.emplace_back(wcode::Directive{std::move(name), std::move(args), ++line_});
    return *this;
  }
  /// `rows` rows of width `warps`: alternating lift patterns, most warps released, D alternating
  /// starting with D`first`.
  ProgramBuilder& rows(int rows, int warps, int first = 0) {
    for (int r = first; r < rows + first; ++r) {
      std::string b, c;
      for (int w = 0; w < warps; ++w) {
        b.push_back(((w + r) % 2) ? '1' : '0');
        c.push_back((w + r) % 5 == 0 && r % 3 == 0 ? '0' : '1');  // some holds, so per-warp totals differ
      }
      B(b).C(c).D(r % 2);
    }
    return *this;
  }
  wcode::Program program() const { return p_; }

private:
  ProgramBuilder& ins(wcode::Op op, const std::string& bits, int dir) {
    wcode::Instruction in;
    in.op = op;
    for (char ch : bits) in.bits.push_back(ch == '1' ? 1 : 0);
    in.direction = dir;
    in.line = ++line_;
    p_.statements.emplace_back(std::move(in));
    return *this;
  }
  wcode::Program p_;
  int line_ = 0;
};

/// A backend that records every capability call (as the motion it stands for) and
/// forwards it to a simulator; optionally throws a "crash" before motion number `crash_at`,
/// or between motion number `crash_before_commit` (done and, for home and reset, already
/// saved by the simulator) and its commit, or faults (emergency stop) at motion number `fault_at`.
class RecordingMachine final : public hal::Machine {
public:
  struct Crash {};
  explicit RecordingMachine(hal::Profile p, std::string state_path = "")
      : sim_(std::move(p), 0, std::move(state_path)), j_(*this), w_(*this), r_(*this), l_(*this), c_(*this), s_(*this) {}
  std::vector<std::string> log;
  long crash_at = -1;
  long crash_before_commit = -1;
  long fault_at = -1;  ///< press the emergency stop just before motion number `fault_at`

  std::string backend_name() const override { return "recording-sim"; }
  const hal::Profile& profile() const override { return sim_.profile(); }
  hal::Jacquard& jacquard() override { return j_; }
  hal::WarpBeams& beams() override { return w_; }
  hal::Reed& reed() override { return r_; }
  hal::Limiters& limiters() override { return l_; }
  hal::Clamp& clamp() override { return c_; }
  hal::Shuttle& shuttle() override { return s_; }
  const hal::Sensors& sensors() const override { return sim_.sensors(); }
  void reset() override { rec(hal::Motion::make_reset()); }
  void home(hal::Side side) override { rec(hal::Motion::make_home(side)); }
  void park() override { rec(hal::Motion::make_park()); }
  void estop() noexcept override { sim_.estop(); }
  bool faulted() const override { return sim_.faulted(); }
  hal::MachineState state() const override { return sim_.state(); }
  void tag_next(const hal::MotionTag& tag) override { sim_.tag_next(tag); }
  void commit(const hal::MotionTag& tag) override {
    if (crash_before_commit >= 0 && static_cast<long>(log.size()) == crash_before_commit + 1) throw Crash{};
    sim_.commit(tag);
  }

  void rec(const hal::Motion& m) {
    if (crash_at >= 0 && static_cast<long>(log.size()) == crash_at) throw Crash{};
    if (fault_at >= 0 && static_cast<long>(log.size()) == fault_at) sim_.estop();
    log.push_back(hal::describe(m));
    hal::perform(sim_, m);
  }

private:
  struct J final : hal::Jacquard {
    RecordingMachine& m;
    explicit J(RecordingMachine& x) : m(x) {}
    int hooks() const override { return m.sim_.jacquard().hooks(); }
    void move_platform(hal::Platform to) override { m.rec(hal::Motion::make_platform(to)); }
    void set_solenoids(const hal::WarpBits& b) override { m.rec(hal::Motion::make_solenoids(b)); }
  };
  struct W final : hal::WarpBeams {
    RecordingMachine& m;
    explicit W(RecordingMachine& x) : m(x) {}
    int beams() const override { return m.sim_.beams().beams(); }
    void release(const hal::WarpBits& b, double mm) override { m.rec(hal::Motion::make_release(b, mm)); }
    void pull(const hal::WarpBits& b, double mm) override { m.rec(hal::Motion::make_pull(b, mm)); }
  };
  struct R final : hal::Reed {
    RecordingMachine& m;
    explicit R(RecordingMachine& x) : m(x) {}
    void move_to(hal::ReedPos to) override { m.rec(hal::Motion::make_reed(to)); }
    void shift_middle_blade(bool hold) override { m.rec(hal::Motion::make_blade(hold)); }
  };
  struct L final : hal::Limiters {
    RecordingMachine& m;
    explicit L(RecordingMachine& x) : m(x) {}
    void set_closed(bool c) override { m.rec(hal::Motion::make_limiters(c)); }
  };
  struct C final : hal::Clamp {
    RecordingMachine& m;
    explicit C(RecordingMachine& x) : m(x) {}
    void set_pressing(bool p) override { m.rec(hal::Motion::make_clamp(p)); }
  };
  struct S final : hal::Shuttle {
    RecordingMachine& m;
    explicit S(RecordingMachine& x) : m(x) {}
    hal::Side side() const override { return m.sim_.shuttle().side(); }
    void travel(hal::Side to, double mm) override { m.rec(hal::Motion::make_shuttle(to, mm)); }
  };
  hal::SimMachine sim_;
  J j_;
  W w_;
  R r_;
  L l_;
  C c_;
  S s_;
};

}  // namespace weave::test
