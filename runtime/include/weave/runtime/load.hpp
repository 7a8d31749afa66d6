// Loading a W-code file into a runnable job: read and validate (weave::wcode), then lower for the machine.
#pragma once

#include <cstdio>
#include <optional>
#include <string>

#include "weave/hal/profile.hpp"
#include "weave/runtime/plan.hpp"
#include "weave/runtime/report.hpp"
#include "weave/wcode/program.hpp"

namespace weave::runtime {

/// Reads `path`, validates it with wcode::check_wcode against the machine's width
/// (profile.warps) and lowers it with plan(). Warnings go to `warnings` (may be null).
/// Throws diag::UserError with every located diagnostic when the file cannot be read,
/// is malformed, or does not fit the machine: nothing has moved yet.
Job load_job(const std::string& path, const hal::Profile& profile, std::FILE* warnings = stderr);

/// How `weave run`/`weave repl` choose the machine's width.
struct MachineChoice {
  std::optional<int> warps;    ///< --machine-warps N: the machine has N warps (wins over everything)
  std::string source = "--machine-warps";  ///< where `warps` came from (--machine-warps or the backend's own width)
  bool profile_fixed = false;  ///< --profile given: its `warps` is the machine's (a real machine's width)
};

/// load_job for a machine whose width may come from the file: with `choice.warps` the
/// machine has that many warps; else with a fixed profile its `warps`; else the file's
/// `@machine warps=N` (the compiled machine profile), else the prototype's 100.
/// `profile.warps` is set to the width chosen, so the backend models that machine.
Job load_job_for_machine(const std::string& path, hal::Profile& profile, const MachineChoice& choice,
                         std::FILE* warnings = stderr);

/// The machine a W-code names, into `profile`: `@machine name=` and the `@timing` phases
/// (hal::Profile::set_phases), so that check and run estimate with the model compile used.
/// load_job_for_machine does this unless the profile is fixed (--profile: the real machine).
void read_machine(const wcode::Program& program, hal::Profile& profile);

/// The dry run of `weave check`: lowers an already validated `program` (read from `src`)
/// for the prototype as the W-code describes it (read_machine) narrowed/widened to
/// `machine_warps`, runs it on an in-memory simulator. Throws diag::UserError on a violation.
DryRun dry_run_program(const wcode::Program& program, const diag::SourcePtr& src, int machine_warps);

}  // namespace weave::runtime
