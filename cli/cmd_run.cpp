// `weave run`: execute a W-code job on a backend, with progress, log, report, journal and resume.
#include <cmath>
#include <cstdio>
#include <string>
#include <memory>
#include <vector>
#include <unistd.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "weave/hal/backends.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/diag/terminal.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/runtime/console.hpp"
#include "weave/runtime/load.hpp"
#include "weave/runtime/report.hpp"

namespace weave::cli {

namespace {

struct RunOptions : MachineOptions {
  std::string file;
  std::string report;
  std::string journal;
  bool resume = false;
  bool after_reset = false;
  bool yes = false;
  std::string log;
  bool quiet = false;
  bool verbose = false;
};

/// The whole command that continues this job with --resume (and --after-reset), every option
/// that was given included, quoted for the shell: typed as printed, it works.
std::string continue_command(const RunOptions& o, bool after_reset) {
  std::vector<std::string> w{program_path(), "run", o.file, "--backend", o.backend};
  auto opt = [&](const char* name, const std::string& value) {
    if (!value.empty()) w.insert(w.end(), {name, value});
  };
  opt("--device", o.device);
  if (o.baud != 115200) opt("--baud", std::to_string(o.baud));
  opt("--pins", o.pins);
  opt("--profile", o.profile);
  if (o.machine_warps > 0) opt("--machine-warps", std::to_string(o.machine_warps));
  if (o.speed != 0) opt("--speed", fmt::format("{}", o.speed));
  opt("--state", o.state);
  opt("--journal", o.journal);
  w.push_back("--resume");
  if (after_reset) w.push_back("--after-reset");
  if (o.yes) w.push_back("--yes");
  opt("--report", o.report);
  opt("--log", o.log);
  if (o.quiet) w.push_back("-q");
  if (o.verbose) w.push_back("-v");
  std::string line;
  for (const auto& x : w) line += (line.empty() ? "" : " ") + shell_quote(x);
  return line;
}

int run_job(const RunOptions& o) {
  if (const std::string why = unused_option(o); !why.empty()) {
    fmt::print(stderr, "weave run: {}\n", why);
    return bad_usage;
  }
  if (o.after_reset && !o.resume) {
    fmt::print(stderr, "weave run: --after-reset continues a job after the machine's controller was reset: it needs "
                       "--resume --journal FILE\n");
    return bad_usage;
  }
  if (o.resume && o.journal.empty()) {
    fmt::print(stderr, "weave run: --resume needs --journal FILE (the journal of the job to continue)\n");
    return bad_usage;
  }
  if (o.resume && o.backend == "sim" && o.state.empty()) {
    fmt::print(stderr, "weave run: --resume on the simulator needs --state FILE: without it the simulated machine "
                       "keeps nothing between runs\n");
    return bad_usage;
  }
  if (o.resume && o.backend == "gpio") {
    fmt::print(stderr, "weave run: --resume is not available on the GPIO bench rig: it keeps no machine state between "
                       "runs (docs/gpio.md); run the job again from the start\n");
    return bad_usage;
  }
  // Every output path is judged before anything runs (a bad --report must not wait for
  // the end of a long job); everything about the file is checked before the machine is
  // even opened; one run per journal and per machine state at a time, for the whole run.
  for (const std::string* out : {&o.report, &o.journal, &o.log})  // --state: open_machine
    if (!out->empty())
      diag::check_output_path(*out, false, out == &o.log || (out == &o.journal && o.resume));
  std::optional<diag::FileLock> journal_lock;
  OpenedMachine opened = open_machine(o, o.file, [&] {
    if (!o.journal.empty()) journal_lock.emplace(o.journal, "journal");
  });
  const runtime::Job& job = *opened.job;
  const hal::Profile& profile = opened.profile;
  auto& machine = opened.machine;

  std::optional<runtime::JournalContents> contents;
  std::optional<runtime::Journal> journal;
  if (!o.journal.empty()) {
    if (o.resume) {
      contents = runtime::Journal::read(o.journal, job.sha256, job.steps.size());
      journal.emplace(runtime::Journal::reopen(o.journal, *contents, job.sha256, job.steps.size()));
    } else {
      journal.emplace(runtime::Journal::create(o.journal, job.sha256, job.steps.size()));
    }
  }
  std::unique_ptr<runtime::CommandLog> log;
  if (!o.log.empty()) log = std::make_unique<runtime::CommandLog>(o.log);

  std::atomic<int>& interrupts = runtime::install_stop_handlers();
  runtime::ConsoleOperator op(o.yes, interrupts, stderr, log.get(), o.quiet);
  runtime::Progress progress(job, stderr, diag::ansi_terminal(STDERR_FILENO), o.speed, o.verbose ? 0.0 : 5.0);
  if (!o.quiet) {
    try {
      progress.set_estimate(runtime::dry_run(job, profile).estimated_minutes * 60, profile.timings.inlay_s);
    } catch (const diag::UserError&) {
      // The real run reports the violation with its context; the bar extrapolates meanwhile.
    }
  }
  runtime::Executor* exp = nullptr;
  auto observer = [&](const runtime::Event& e) {
    if (log) log->event(e, machine->state());
    if (!o.quiet && exp) progress.event(e, *exp, machine->state());
  };
  runtime::Executor ex(job, *machine, journal ? &*journal : nullptr, &op, observer);
  exp = &ex;
  ex.interrupts = &interrupts;
  if (log) log->write(fmt::format("{} {} on backend {} (machine `{}`, {} rows, {} warps)",
                                  o.resume ? "resume" : "start", o.file, o.backend, profile.name, job.rows, job.warps));
  // The controller lost the machine's state mid-job: say what happened and what to type.
  auto controller_reset = [&](const diag::UserError& e) {
    e.diagnostics().print(stderr);
    if (journal)
      fmt::print(stderr,
                 "weave run: the machine's controller was reset during the job: {} of {} rows are recorded in journal "
                 "{}. Check the machine (the warps threaded and tensioned, the fabric held in the clamp, the "
                 "shuttle's weft, nothing in the reed's way), then continue with:\n  {}\n",
                 ex.rows_woven(), job.rows, o.journal, continue_command(o, true));
    else
      fmt::print(stderr, "weave run: the machine's controller was reset during the job; without --journal it cannot "
                         "be continued: check the machine and run the job again from the start\n");
    return bad_input;
  };
  if (contents) {
    runtime::ResumeOptions ro;
    ro.after_reset = o.after_reset;
    ro.after_reset_command = continue_command(o, true);
    try {
      ex.resume(*contents, ro);
    } catch (const diag::UserError& e) {
      if (!machine->was_reset()) throw;
      return controller_reset(e);
    }
  }
  if (journal) {
    journal->start();
    if (const std::string id = machine->boot_id(); !id.empty()) journal->machine(id);
  }

  auto write_report = [&](const std::string& error) {
    if (!o.report.empty()) diag::write_file_atomic(o.report, runtime::report_json(ex, *machine, error));
  };
  runtime::Executor::Outcome outcome{};
  try {
    outcome = ex.run();
  } catch (const diag::UserError& e) {
    progress.finish();
    write_report(e.diagnostics().str());
    if (log) log->write("stopped on error: " + e.diagnostics().str());
    if (!machine->was_reset()) throw;
    return controller_reset(e);
  }
  progress.finish();
  write_report("");
  const hal::MachineState s = machine->state();
  if (outcome != runtime::Executor::Outcome::finished) {
    std::string why = ex.stop_reason();
    if (!op.refusal().empty()) why += ": " + op.refusal();
    fmt::print(stderr, "weave run: {}; {} of {} rows woven{}\n", why, ex.rows_woven(), job.rows,
               journal ? fmt::format("; continue with:\n  {}", continue_command(o, false)) : std::string());
    if (log) log->write(why);
    if (log && !log->error().empty()) fmt::print(stderr, "weave run: {}\n", log->error());
    return bad_input;
  }
  if (!o.quiet)
    fmt::print("{}: {} of {} rows woven on `{}` in {:.1f} min of machine time (the job's estimate, in-lays "
               "included: {:.1f} min), weft {}{}\n",
               o.file, ex.rows_woven(), job.rows, o.backend, (s.clock_s - ex.interruption_seconds()) / 60,
               runtime::estimated_minutes(ex, *machine), diag::mm(s.weft_mm), o.report.empty() ? "" : "; report " + o.report);
  if (log) log->write(fmt::format("finished: {} rows", ex.rows_woven()));
  if (log && !log->error().empty()) {
    fmt::print(stderr, "weave run: the job finished, but {}\n", log->error());
    return bad_input;
  }
  return ok;
}

}  // namespace

void register_run(Registry& r) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* app = r.add("run", "Run a W-code job on a machine backend (sim: dry run with time and thread estimates)",
                        [o] { return run_job(*o); });
  app->add_option("FILE", o->file, "the W-code file (.wcode)")->required()->type_name("FILE");
  add_machine_options(app, *o);
  app->add_option("--report", o->report, "write the run report (JSON) here")->type_name("R.json");
  app->add_option("--journal", o->journal, "record every command durably here (for --resume)")->type_name("FILE");
  app->add_flag("--resume", o->resume, "continue the job recorded in --journal after a crash or stop");
  app->add_flag("--after-reset", o->after_reset,
                "with --resume: the machine's controller was reset and the machine checked; reset and home it, give "
                "it the journal's counts and go on (docs/runtime.md)");
  app->add_flag("-y,--yes", o->yes, "confirm W-code pauses automatically (logged); for unattended runs");
  app->add_option("--log", o->log, "append a timestamped line per command to this file")->type_name("FILE");
  CLI::Option* quiet = app->add_flag("-q,--quiet", o->quiet,
                "print only errors and why a run stopped: no progress, no summary, no --yes \"auto-continued\" lines");
  app->add_flag("-v,--verbose", o->verbose,
                "off a terminal, a progress line for every row (default: one every 5 s, and the last row)")
      ->excludes(quiet);
}

}  // namespace weave::cli
