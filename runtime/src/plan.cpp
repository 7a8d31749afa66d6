// The lowering from W-code to motions and the static checks that need the machine profile.
#include "weave/runtime/plan.hpp"

#include <cmath>
#include <optional>

#include <fmt/core.h>

#include "weave/diag/numbers.hpp"

namespace weave::runtime {

using hal::Motion;

std::string Step::where() const {
  std::string s;
  if (row > 0 && kind == Kind::command && op != wcode::Op::end) s += fmt::format("row {}, ", row);
  if (line > 0) s += fmt::format("line {}, ", line);
  return s + text;
}

std::size_t Job::step_of(std::size_t stmt) const {
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (steps[i].stmt == stmt) return i;
  return steps.size();
}

namespace {

diag::Diagnostic located(const diag::SourcePtr& src, const std::string& path, int line, std::string message) {
  if (src && line > 0) return diag::Diagnostic::at(diag::Severity::error, *src, line, 1, std::move(message));
  return diag::Diagnostic::at(diag::Severity::error, diag::Location{src ? src->path() : path, line, 0},
                              std::move(message));
}

}  // namespace

diag::UserError job_error(const Job& job, const Step& step, const std::string& message) {
  return diag::UserError(located(job.source, job.path, step.line, step.where() + ": " + message));
}

Job plan(const wcode::Program& program, const hal::Profile& profile, diag::SourcePtr source, std::string sha256) {
  Job job;
  job.source = source;
  job.path = source ? source->path() : "";
  job.sha256 = std::move(sha256);
  const auto& stmts = program.statements;
  auto fail = [&](int line, std::string msg) -> diag::UserError {
    return diag::UserError(located(source, job.path, line, std::move(msg)));
  };

  // The job's width and first shuttle side, needed before lowering A.
  int first_width_line = 0;
  std::optional<hal::Side> first_from;
  for (const auto& st : stmts) {
    const auto* in = std::get_if<wcode::Instruction>(&st);
    if (!in) continue;
    if (in->op == wcode::Op::lift || in->op == wcode::Op::release) {
      const int w = static_cast<int>(in->bits.size());
      if (w > profile.warps)
        throw fail(in->line, fmt::format("the W-code is {} warps wide but machine `{}` has only {} warps: recompile "
                                         "for this machine or use a wider one",
                                         w, profile.name, profile.warps));
      if (job.warps == 0) {
        job.warps = w;
        first_width_line = in->line;
      } else if (w != job.warps) {
        throw fail(in->line, fmt::format("{} has {} warp bits but the job's first B/C (line {}) has {}: every B and C "
                                         "line must have one bit per warp",
                                         wcode::spec(in->op).letter, w, first_width_line, job.warps));
      }
    }
    if (in->op == wcode::Op::shuttle && !first_from) first_from = in->direction == 0 ? hal::Side::left : hal::Side::right;
  }

  double stitch_height = profile.stitch_height_mm;
  double next_weft = -1;  // < 0: none given for the next row
  std::vector<Step> pending_pauses;
  int row = 1;
  int row_releases = 0;  // C lines of the current row so far
  bool released = false;
  job.expected_warp_mm.assign(static_cast<std::size_t>(job.warps), 0.0);

  auto flush_pauses = [&](int at_row) {
    for (auto& p : pending_pauses) {
      p.row = at_row;
      job.steps.push_back(std::move(p));
    }
    pending_pauses.clear();
  };

  for (std::size_t i = 0; i < stmts.size(); ++i) {
    if (const auto* d = std::get_if<wcode::Directive>(&stmts[i])) {
      static const std::string none;
      auto number = [&](const std::string& key) -> std::optional<double> {
        const std::string& v = d->get(key, none);
        if (v.empty()) return std::nullopt;
        auto n = d->number(key);
        if (!n || !(*n > 0)) throw fail(d->line, fmt::format("@{} {}={} must be a positive number", d->name, key, v));
        return n;
      };
      if (d->name == "stitch") {
        if (auto w = number("width_mm"); w && std::fabs(*w - profile.stitch_width_mm) > 1e-9)
          throw fail(d->line, fmt::format("@stitch width_mm={} but machine `{}` has a fixed reed pitch of {}",
                                          diag::number(*w), profile.name, diag::mm(profile.stitch_width_mm)));
        if (auto h = number("height_mm")) {
          if (*h < profile.stitch_height_min_mm || *h > profile.stitch_height_max_mm)
            throw fail(d->line, fmt::format("@stitch height_mm={} is outside machine `{}`'s stitch height range {}",
                                            diag::number(*h), profile.name,
                                            diag::range(profile.stitch_height_min_mm, profile.stitch_height_max_mm, "mm")));
          stitch_height = *h;
        }
      } else if (d->name == "row") {
        next_weft = number("length_mm").value_or(-1);
      } else if (d->name == "machine") {
        const std::string& w = d->get("warps", none);
        if (!w.empty()) {
          auto n = d->number("warps");
          if (!n || *n < 1 || std::floor(*n) != *n)
            throw fail(d->line, fmt::format("@machine warps={} must be a positive integer", w));
          // A machine narrower than the one compiled for still runs the job when the job's own
          // width fits (checked on its B/C lines above): the unused warps are held.
        }
      } else if (d->name == "pause" || d->name == "inlay") {
        Step p;
        p.kind = Step::Kind::pause;
        p.stmt = i;
        p.line = d->line;
        p.text = "@" + d->name;
        if (d->name == "pause") {
          const std::string& msg = d->get("message", none);
          p.message = msg.empty() ? "paused by the W-code" : msg;
        } else {
          const std::string& mat = d->get("material", none);
          p.message = mat.empty() ? "lay in the in-lay thread" : "lay in the in-lay thread: " + mat;
        }
        for (const auto& [k, v] : d->args) p.text += " " + k + "=" + v;
        pending_pauses.push_back(std::move(p));
      }
      continue;
    }
    const auto* in = std::get_if<wcode::Instruction>(&stmts[i]);
    if (!in) continue;
    Step s;
    s.stmt = i;
    s.line = in->line;
    s.op = in->op;
    s.text = std::string(1, wcode::spec(in->op).letter);
    hal::WarpBits bits(in->bits.begin(), in->bits.end());
    switch (in->op) {
      case wcode::Op::init:
        s.row = 0;
        s.motions = {Motion::make_reset(), Motion::make_home(first_from.value_or(hal::Side::left))};
        break;
      case wcode::Op::lift:
        flush_pauses(row);
        s.row = row;
        s.text += hal::bits_text(bits);
        s.motions = {Motion::make_platform(hal::Platform::down), Motion::make_solenoids(bits),
                     Motion::make_platform(hal::Platform::up)};
        row_releases = 0;
        break;
      case wcode::Op::release:
        // Each C line of a row releases one s_h more; the row's total is the beams' limit.
        if (wcode::releases_exceed(++row_releases, stitch_height, profile.stitch_height_max_mm))
          throw fail(in->line, fmt::format("row {}'s C line {} releases {} x {} = {} a row, beyond machine `{}`'s "
                                           "stitch height maximum {} (above it the beams lose the tension): use at "
                                           "most {} C lines a row at this stitch height",
                                           row, row_releases, row_releases, diag::mm(stitch_height),
                                           diag::mm(row_releases * stitch_height), profile.name,
                                           diag::mm(profile.stitch_height_max_mm),
                                           wcode::releases_fitting(stitch_height, profile.stitch_height_max_mm)));
        s.row = row;
        s.text += hal::bits_text(bits);
        if (!released) job.stitch_height_mm = stitch_height;
        released = true;
        for (std::size_t w = 0; w < bits.size(); ++w)
          if (bits[w]) job.expected_warp_mm[w] += stitch_height;
        s.motions = {Motion::make_release(bits, stitch_height)};
        break;
      case wcode::Op::shuttle: {
        s.row = row;
        s.text += in->direction == 0 ? "0" : "1";
        const hal::Side to = in->direction == 0 ? hal::Side::right : hal::Side::left;
        const double weft = next_weft >= 0 ? next_weft : job.warps * profile.stitch_width_mm;
        next_weft = -1;
        job.expected_weft_mm += weft;
        s.motions = {Motion::make_reed(hal::ReedPos::near_heddle),
                     Motion::make_shuttle(to, weft),
                     Motion::make_reed(hal::ReedPos::middle),
                     Motion::make_limiters(true),
                     Motion::make_blade(true),
                     Motion::make_clamp(false),
                     Motion::make_reed(hal::ReedPos::under_clamp),
                     Motion::make_clamp(true),
                     Motion::make_blade(false),
                     Motion::make_limiters(false),
                     Motion::make_reed(hal::ReedPos::near_heddle)};
        ++row;
        ++job.rows;
        break;
      }
      case wcode::Op::end:
        flush_pauses(row);
        s.row = job.rows + 1;
        s.motions = {Motion::make_park()};
        break;
    }
    job.steps.push_back(std::move(s));
  }
  flush_pauses(row);
  if (!released) job.stitch_height_mm = stitch_height;
  return job;
}

}  // namespace weave::runtime
