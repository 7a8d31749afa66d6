// Building the run report from the executor's position and the machine's own accounting.
#include "weave/runtime/report.hpp"

#include <algorithm>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "weave/diag/numbers.hpp"
#include "weave/hal/backends.hpp"

namespace weave::runtime {
namespace {

// The operator's in-lay time of every @inlay the run has passed (part of the job's estimate).
double inlay_seconds(const Executor& ex, double inlay_s) {
  const Job& job = ex.job();
  int inlays = 0;
  for (std::size_t i = 0; i < job.steps.size() && i < ex.position(); ++i)
    if (job.steps[i].kind == Step::Kind::pause && job.steps[i].text.rfind("@inlay", 0) == 0) ++inlays;
  return inlays * inlay_s;
}

}  // namespace

double job_seconds(const Executor& ex, const hal::MachineState& state, double inlay_s) {
  return state.clock_s - ex.interruption_seconds() + inlay_seconds(ex, inlay_s);
}

double estimated_minutes(const Executor& ex, const hal::Machine& machine) {
  return job_seconds(ex, machine.state(), machine.profile().timings.inlay_s) / 60.0;
}

std::string report_json(const Executor& ex, const hal::Machine& machine, const std::string& error) {
  const Job& job = ex.job();
  const hal::MachineState s = machine.state();
  nlohmann::ordered_json j;
  j["format"] = "weave-run-report-1";
  j["wcode"] = job.path;
  j["sha256"] = job.sha256;
  j["backend"] = machine.backend_name();
  j["machine"] = machine.profile().name;
  j["completed"] = ex.finished();
  j["stopped"] = ex.stop_reason().empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(ex.stop_reason());
  j["error"] = error.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(error);
  j["rows_total"] = job.rows;
  j["rows_woven"] = ex.rows_woven();
  std::size_t commands = 0;
  std::size_t done = 0;
  for (std::size_t i = 0; i < job.steps.size(); ++i)
    if (job.steps[i].kind == Step::Kind::command) {
      ++commands;
      if (i < ex.position()) ++done;
    }
  j["commands_total"] = commands;
  j["commands_done"] = done;
  j["warps"] = job.warps;
  j["stitch_height_mm"] = job.stitch_height_mm;
  // Job time: the machine clock without the parks and restorings of interruptions.
  const double job_s = s.clock_s - ex.interruption_seconds();
  j["estimated_minutes"] = estimated_minutes(ex, machine);
  j["machine_seconds"] = job_s;
  j["interruption_seconds"] = ex.interruption_seconds();
  j["seconds_per_row"] = ex.rows_woven() > 0 ? job_s / ex.rows_woven() : 0.0;
  std::vector<double> warp(s.paid_out_mm.begin(),
                           s.paid_out_mm.begin() + std::min<std::ptrdiff_t>(job.warps, static_cast<std::ptrdiff_t>(s.paid_out_mm.size())));
  j["warp_consumption_mm"] = warp;
  j["warp_consumption_total_mm"] = [&] {
    double t = 0;
    for (double v : warp) t += v;
    return t;
  }();
  j["weft_consumption_mm"] = s.weft_mm;
  j["shuttle_travels"] = s.travels;
  j["beatups"] = s.beatups;
  const ResumeInfo& r = ex.resume_info();
  if (!r.resumed) {
    j["resumed"] = nullptr;
  } else {
    nlohmann::ordered_json rj;
    rj["earlier_sessions"] = r.sessions;
    rj["steps_already_done"] = r.steps_already_done;
    rj["rows_already_woven"] = r.rows_already_woven;
    rj["torn_record_dropped"] = r.torn_tail;
    rj["after_reset"] = r.after_reset;
    if (r.in_flight) {
      const Step& st = job.steps[*r.in_flight];
      rj["in_flight"] = {{"command", st.text}, {"line", st.line},           {"row", st.row},
                         {"motions_done", r.in_flight_motions_done},        {"motions_total", st.motions.size()},
                         {"action", r.in_flight_action}};
    } else {
      rj["in_flight"] = nullptr;
    }
    j["resumed"] = rj;
  }
  diag::tidy_numbers(j);
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

DryRun dry_run(const Job& job, const hal::Profile& profile) {
  const auto sim = hal::open_backend("replay", profile, {});
  AlwaysResume op;
  Executor ex(job, *sim, nullptr, &op);
  ex.run();
  DryRun d;
  d.report = report_json(ex, *sim);
  const hal::MachineState s = sim->state();
  d.machine = profile.name;
  d.rows = ex.rows_woven();
  d.machine_seconds = s.clock_s - ex.interruption_seconds();
  d.estimated_minutes = job_seconds(ex, s, profile.timings.inlay_s) / 60.0;
  d.seconds_per_row = d.rows > 0 ? d.machine_seconds / d.rows : 0.0;
  const auto first = s.paid_out_mm.begin();
  const auto last = first + std::min<std::ptrdiff_t>(job.warps, static_cast<std::ptrdiff_t>(s.paid_out_mm.size()));
  if (first != last) {
    d.warp_min_mm = *std::min_element(first, last);
    d.warp_max_mm = *std::max_element(first, last);
  }
  d.weft_mm = s.weft_mm;
  return d;
}

std::string dry_run_summary(const DryRun& d) {
  return fmt::format("dry run: {} on `{}`, estimated {} min ({} s/row), warp {} per thread, weft {}",
                     diag::count(d.rows, "row"), d.machine, diag::number(d.estimated_minutes, 1),
                     diag::number(d.seconds_per_row, 1), diag::range(d.warp_min_mm, d.warp_max_mm, "mm", 2),
                     diag::mm(d.weft_mm));
}

}  // namespace weave::runtime
