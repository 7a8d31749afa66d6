// The run report: what the machine has woven and consumed for the whole job, and how the run got there.
#pragma once

#include <string>

#include "weave/runtime/executor.hpp"

namespace weave::runtime {

/// JSON text (stable key order) with at least: rows_woven, rows_total, completed,
/// estimated_minutes (the machine clock since A, so a resumed job reports the whole job,
/// plus the profile's in-lay time for every @inlay passed: the estimate `weave compile`
/// made of the same job),
/// warp_consumption_mm (one entry per warp of the job, from the machine's beam
/// accounting), weft_consumption_mm, `resumed` (null, or what the resume found) and
/// `error` (null, or why the run stopped on a violation or fault).
std::string report_json(const Executor& ex, const hal::Machine& machine, const std::string& error = "");

/// The job's time so far in minutes, as the report's `estimated_minutes` and compile and check
/// count it: the machine clock without the parks and restorings of interruptions, plus the
/// operator's time for each in-lay woven (hal::Profile::timings.inlay_s).
double estimated_minutes(const Executor& ex, const hal::Machine& machine);
/// The same in seconds from the machine's `state` and the profile's in-lay time `inlay_s`:
/// the one definition of "the job's time so far" (the progress line counts with it too).
double job_seconds(const Executor& ex, const hal::MachineState& state, double inlay_s);

/// What a dry run found.
struct DryRun {
  std::string report;            ///< report_json of the finished run
  std::string machine;           ///< the profile's name
  int rows = 0;                  ///< rows woven
  double machine_seconds = 0;    ///< the machine clock (without in-lay time)
  double estimated_minutes = 0;  ///< as in the report: machine time plus in-lays
  double seconds_per_row = 0;
  double warp_min_mm = 0, warp_max_mm = 0;  ///< least and most paid out by one warp
  double weft_mm = 0;
};

/// Runs `job` on a fresh in-memory simulator of `profile` (hal::open_backend("replay")),
/// instantly, with every pause auto-confirmed: the dry run of `weave check` and of the
/// progress estimate of `weave run`. Throws diag::UserError (located) on the first
/// precondition violation or machine fault.
DryRun dry_run(const Job& job, const hal::Profile& profile);

/// One line for a terminal: "dry run: 18 rows on `prototype`, estimated 18.9 min (63.0 s/row), warp 0..72 mm per thread, weft 504 mm".
std::string dry_run_summary(const DryRun& run);

}  // namespace weave::runtime
