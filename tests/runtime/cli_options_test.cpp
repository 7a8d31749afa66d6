// `weave run` end to end on what the operator is told and what is refused: options a backend does not use, where a width limit comes from, the command printed after a stop (typed as printed), and tampered state and journal files.
#include <catch2/catch.hpp>

#include <chrono>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "command_line.hpp"
#include "data_path.hpp"
#include "process.hpp"
#include "slurp.hpp"
#include "temp_dir.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/runtime/journal.hpp"

using namespace weave;
using weave::test::slurp;
using weave::test::TempDir;
using weave::test::run_weave;

namespace {

std::string example(const std::string& name) { return test::data_path("acceptance/knit/" + name + ".wcode"); }

}  // namespace

TEST_CASE("weave run: an option the backend does not use is refused with exit 2 and says why", "[runtime][cli]") {
  TempDir dir("unused-options");
  const std::string job = example("sample1"), state = dir.file("s.json");
  const std::string socket = "unix:" + dir.file("no.sock");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"run", job, "--backend", "mcu", "--device", socket, "--speed", "2"}, "--speed is not used by --backend mcu"},
      {{"run", job, "--backend", "mcu", "--device", socket, "--state", state}, "--state is not used by --backend mcu"},
      {{"run", job, "--backend", "mcu", "--device", socket, "--baud", "9600"}, "a unix: socket has no serial rate"},
      {{"run", job, "--backend", "mcu", "--device", socket, "--pins", "p.json"}, "--pins is not used by --backend mcu"},
      {{"run", job, "--device", "/dev/ttyUSB0"}, "--device is not used by --backend sim"},
      {{"run", job, "--baud", "9600"}, "--baud is not used by --backend sim"},
      {{"run", job, "--backend", "sim", "--pins", "p.json"}, "--pins is not used by --backend sim"},
      {{"run", job, "--backend", "gpio", "--device", "virtual:" + dir.file("t.vcd"), "--state", state},
       "--state is not used by --backend gpio"},
      {{"repl", job, "--backend", "sim", "--device", "/dev/ttyUSB0"}, "--device is not used by --backend sim"},
      {{"run", job, "--backend", "foo"}, "unknown backend `foo`; the backends are sim, mcu, gpio"},
      {{"run", job, "--backend", "replay"}, "unknown backend `replay`"},
  };
  for (const auto& [args, message] : cases) {
    INFO(args[0] << " " << args[2] << " ... " << args.back());
    const auto r = run_weave(dir, args);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(message));
    if (args[3] != "replay") CHECK_THAT(r.err, !Catch::Contains("replay"));  // the runtime's own backend is not offered
  }
  CHECK_FALSE(std::filesystem::exists(state));
  CHECK_FALSE(std::filesystem::exists(dir.file("t.vcd")));
}

TEST_CASE("weave run: a job too wide for the gpio rig names the rig's own width as the limit", "[runtime][cli]") {
  TempDir dir("gpio-width");
  const auto r = run_weave(dir, {"run", example("sample3"), "--backend", "gpio", "--device", "virtual:" + dir.file("t.vcd")});
  if (r.err.find("not available in this build") != std::string::npos) {
    WARN("weave was built without the gpio backend");
    return;
  }
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("drives 24 warps but the machine has 16 (limit from the `gpio` backend's own width)"));
  CHECK_THAT(r.err, !Catch::Contains("limit from --machine-warps"));
  const auto given = run_weave(dir, {"run", example("sample3"), "--backend", "gpio", "--device",
                                     "virtual:" + dir.file("t.vcd"), "--machine-warps", "20"});
  CHECK_THAT(given.err, Catch::Contains("(limit from --machine-warps)"));
}

TEST_CASE("weave run: after SIGTERM the command printed, typed as printed, finishes the job", "[runtime][cli]") {
  TempDir dir("sigterm-hint");
  const std::string journal = dir.file("j1"), state = dir.file("s1"), report = dir.file("r.json");
  // 300 times the machine's pace: each row takes 0.2 s, so the job is still weaving when the
  // journal shows its first command done.
  const pid_t pid = test::spawn({test::weave_exe(), "run", example("sample1"), "--speed", "300", "--state", state,
                                 "--journal", journal, "--report", report, "--yes", "-q"},
                                dir.file("out.txt"), dir.file("err.txt"));
  for (int i = 0; i < 5000 && slurp(journal).find("\ndone ") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGTERM);
  REQUIRE(test::wait_exit(pid) == 1);
  const std::string err = slurp(dir.file("err.txt"));
  INFO(err);
  const std::string command = test::printed_command(err);
  REQUIRE_FALSE(command.empty());
  CHECK_THAT(command, Catch::Contains("--state " + state) && Catch::Contains("--journal " + journal) &&
                          Catch::Contains("--resume") && Catch::Contains("--speed 300"));
  const auto words = test::shell_words(command);
  const auto again = test::run(words, dir.path().string());
  INFO(again.err);
  CHECK(again.exit_code == 0);
  const auto r = nlohmann::json::parse(slurp(report));
  CHECK(r.at("completed") == true);
  CHECK(r.at("rows_woven") == 18);
}

TEST_CASE("weave run: a state file changed by hand is refused, naming the field", "[runtime][cli]") {
  TempDir dir("tampered-state");
  const std::string state = dir.file("s.json");
  REQUIRE(run_weave(dir, {"run", example("sample1"), "--state", state, "-q"}).exit_code == 0);
  const std::string good = slurp(state);
  const auto tampered = [&](const std::string& key, const std::string& value) {
    const std::regex field("\"" + key + "\": [^,\n]+");
    REQUIRE(std::regex_search(good, field));
    diag::write_file_atomic(state, std::regex_replace(good, field, "\"" + key + "\": " + value,
                                                      std::regex_constants::format_first_only));
    return run_weave(dir, {"run", example("sample1"), "--state", state, "-q"});
  };
  const std::vector<std::tuple<std::string, std::string, std::string>> cases{
      {"clock_s", "-1e6", "key `clock_s` must be a number 0..10000000000 s, not -1000000"},
      {"clock_s", "1e300", "key `clock_s` must be a number"},
      {"weft_mm", "-3", "key `weft_mm` must be a number 0..1000000000 mm, not -3"},
      {"travels", "-1", "key `travels` must be an integer"},
      {"travels", "99999", "cannot exceed `motions`"},
      {"stmt", "-5", "key `stmt` must be an integer -1.."},
      {"lifted", "\"" + std::string(100, '1') + "\"", "key `lifted` must be"},
      {"clock_s", "1234.5", "key `checksum`"},  // in range, but not what weave wrote
      {"checksum", "\"crc32:00000000\"", "does not match its contents"},
  };
  for (const auto& [key, value, message] : cases) {
    INFO(key << " = " << value);
    const auto r = tampered(key, value);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains(state) && Catch::Contains(message));
  }
  // A paid-out length below zero names the warp.
  const std::regex first_beam("\"paid_out_mm\": \\[\n  [^,\n]+");
  REQUIRE(std::regex_search(good, first_beam));
  diag::write_file_atomic(state, std::regex_replace(good, first_beam, "\"paid_out_mm\": [\n  -2"));
  const auto beam = run_weave(dir, {"run", example("sample1"), "--state", state, "-q"});
  CHECK(beam.exit_code == 1);
  CHECK_THAT(beam.err, Catch::Contains("key `paid_out_mm` entry 0 (warp 1) must be a number 0..1000000000 mm, not -2"));
  // What weave wrote reads back.
  diag::write_file_atomic(state, good);
  CHECK(run_weave(dir, {"run", example("sample1"), "--state", state, "-q"}).exit_code == 0);
}

TEST_CASE("weave run: a journal whose records run backwards or claim days of interruption is refused",
          "[runtime][cli][journal]") {
  TempDir dir("tampered-journal");
  const std::string state = dir.file("s.json"), journal = dir.file("j");
  REQUIRE(run_weave(dir, {"run", example("sample1"), "--state", state, "--journal", journal, "-q"}).exit_code == 0);
  const std::string good = slurp(journal);
  const std::string header = good.substr(0, good.find('\n') + 1);
  using runtime::Journal;
  // Statement 2 done before 1 was ever begun: the records run backwards.
  const std::string skipped = header + Journal::record("start") + Journal::record("begin 0") + Journal::record("done 0") +
                              Journal::record("begin 2") + Journal::record("done 2");
  for (const char* record : {"begin 1", "ack 1"}) {
    INFO(record);
    diag::write_file_atomic(journal, skipped + Journal::record(record));
    const auto r = run_weave(dir, {"run", example("sample1"), "--state", state, "--journal", journal, "--resume", "-q"});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains(std::string(record) + " after statement 2 was done: the job runs in order"));
  }
  const std::vector<std::pair<std::string, std::string>> cases{
      {"interruption 99999999999999", "one park or restoring takes at most 86400 s"},
      {"machine XYZ", "a `machine` record without a boot id in hex"},
      {"lost 7", "lost 7 without its begin"},
  };
  for (const auto& [record, message] : cases) {
    INFO(record);
    diag::write_file_atomic(journal, good + runtime::Journal::record(record) + runtime::Journal::record("start"));
    const auto r = run_weave(dir, {"run", example("sample1"), "--state", state, "--journal", journal, "--resume", "-q"});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains(message));
  }
}
