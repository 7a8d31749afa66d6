// Loading a W-code file into a runnable job: read and validate (weave::wcode), then lower for the machine.
#pragma once

#include <cstdio>
#include <string>

#include "weave/hal/profile.hpp"
#include "weave/runtime/plan.hpp"
#include "weave/wcode/program.hpp"

namespace weave::runtime {

/// Reads `path`, validates it with wcode::check_wcode against the machine's width
/// (profile.warps) and lowers it with plan(). Warnings go to `warnings` (may be null).
/// Throws lang::UserError with every located diagnostic when the file cannot be read,
/// is malformed, or does not fit the machine: nothing has moved yet.
Job load_job(const std::string& path, const hal::Profile& profile, std::FILE* warnings = stderr);

/// The dry run of `weave check`: lowers an already validated `program` (read from `src`)
/// for the prototype narrowed/widened to `machine_warps`, runs it on an in-memory
/// simulator and returns the one-line summary. Throws lang::UserError on a violation.
std::string dry_run_program(const wcode::Program& program, const lang::SourcePtr& src, int machine_warps);

}  // namespace weave::runtime
