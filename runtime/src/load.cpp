// From a W-code file to a Job: one read through the shared reader/validator, one lowering.
#include "weave/diag/diagnostics.hpp"
#include "weave/runtime/load.hpp"

#include "weave/runtime/digest.hpp"
#include "weave/runtime/report.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace weave::runtime {

void read_machine(const wcode::Program& program, hal::Profile& profile) {
  for (const auto& st : program.statements) {
    const auto* d = std::get_if<wcode::Directive>(&st);
    if (!d) continue;
    if (d->name == "machine") {
      if (auto name = d->text("name")) profile.name = *name;
      if (auto lo = d->number("height_min_mm")) profile.stitch_height_min_mm = *lo;
      if (auto hi = d->number("height_max_mm")) profile.stitch_height_max_mm = *hi;
    } else if (d->name == "timing") {
      hal::PhaseTimings t = profile.phases();
      const std::pair<const char*, double*> keys[] = {
          {"init_ms", &t.init_ms},   {"lift_ms", &t.lift_ms}, {"release_ms_per_mm", &t.release_ms_per_mm},
          {"shuttle_ms", &t.shuttle_ms}, {"beat_ms", &t.beat_ms}, {"end_ms", &t.end_ms},
          {"inlay_ms", &t.inlay_ms}};
      for (const auto& [key, slot] : keys)
        if (auto v = d->number(key)) *slot = *v;
      profile.set_phases(t);
    }
  }
}

Job load_job(const std::string& path, const hal::Profile& profile, std::FILE* warnings) {
  auto src = diag::SourceFile::load(path, diag::InputKind::wcode);
  wcode::CheckOptions opt;
  opt.machine_warps = profile.warps;
  wcode::CheckResult r = wcode::check_wcode(*src, opt);
  if (!r.ok()) throw diag::UserError(r.diagnostics);
  if (warnings && !r.diagnostics.empty()) r.diagnostics.print(warnings);
  return plan(r.program, profile, src, sha256_hex(src->text()));
}

Job load_job_for_machine(const std::string& path, hal::Profile& profile, const MachineChoice& choice,
                         std::FILE* warnings) {
  auto src = diag::SourceFile::load(path, diag::InputKind::wcode);
  wcode::CheckOptions opt;
  // A fixed profile is judged by plan() against its own width (with its own message);
  // otherwise the reader applies --machine-warps, or @machine, or the prototype's default.
  if (choice.warps) {
    opt.machine_warps = *choice.warps;
    opt.machine_source = choice.source;
  }
  else if (choice.profile_fixed)
    opt.check_width = false;
  wcode::CheckResult r = wcode::check_wcode(*src, opt);
  if (!r.ok()) throw diag::UserError(r.diagnostics);
  if (warnings && !r.diagnostics.empty()) r.diagnostics.print(warnings);
  if (choice.warps || !choice.profile_fixed) profile.warps = r.summary.machine_warps;
  if (!choice.profile_fixed) read_machine(r.program, profile);
  return plan(r.program, profile, src, sha256_hex(src->text()));
}

DryRun dry_run_program(const wcode::Program& program, const diag::SourcePtr& src, int machine_warps) {
  hal::Profile profile = hal::Profile::prototype();
  read_machine(program, profile);
  if (machine_warps > 0) profile.warps = machine_warps;
  const Job job = plan(program, profile, src, src ? sha256_hex(src->text()) : "");
  return dry_run(job, profile);
}

}  // namespace weave::runtime
