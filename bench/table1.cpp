// Table 1 benchmark: per row end-to-end time, per-pass times, peak memory, ratio to the paper (run by scripts/bench).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "weave/compiler/surface.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_writer.hpp"
#include "weave/wcode/weaving_map.hpp"
#include "machine.hpp"

namespace fs = std::filesystem;
using namespace weave;
using Clock = std::chrono::steady_clock;

namespace {

/// One row of the paper's Table 1 and the job that reproduces it (the same values as the
/// recipe in examples/table1/; the stitch size is read from the recipe itself).
struct Row {
  std::string name;
  std::string recipe;  // examples/table1/<recipe>
  compiler::SurfaceKind kind;
  std::string mesh;    // examples/meshes/<mesh>
  double size;         // hemisphere radius (mm) or mm per mesh unit
  double plane_x;      // source plane x (mm)
  bool darts;
  int max_warps;
  int paper_weft, paper_warp;
  double paper_knit_s, paper_wcode_s;
};

const std::vector<Row> kRows = {
    {"Hemisphere", "hemisphere_72", compiler::SurfaceKind::hemisphere, "", 46, 1, false, 100, 138, 72, 1.64, 0.38},
    {"Hemisphere x2", "hemisphere_144", compiler::SurfaceKind::hemisphere, "", 92, 1, false, 200, 276, 144, 1.67, 1.71},
    {"Vest-Front", "vest_front_71", compiler::SurfaceKind::mesh_file, "mannequin_front.obj", 6.5, 0, false, 100, 170, 71, 1.78, 0.49},
    {"Vest-Front x2", "vest_front_142", compiler::SurfaceKind::mesh_file, "mannequin_front.obj", 13, 0, false, 200, 340, 142, 7.01, 2.01},
    {"Vest-Back", "vest_back_72", compiler::SurfaceKind::mesh_file, "mannequin_back.obj", 6.5, 0, false, 100, 173, 72, 1.97, 0.52},
    {"Vest-Back x2", "vest_back_144", compiler::SurfaceKind::mesh_file, "mannequin_back.obj", 13, 0, false, 200, 346, 144, 7.75, 2.19},
    {"Triple-Peak", "triple_peak_58", compiler::SurfaceKind::mesh_file, "triple_peak.obj", 6.5, 0, true, 100, 190, 58, 0.97, 0.45},
    {"Triple-Peak x2", "triple_peak_116", compiler::SurfaceKind::mesh_file, "triple_peak.obj", 13, 0, true, 200, 380, 116, 3.85, 1.98},
};

std::string g_root;  // repository root
constexpr double kGoal = 50;  // issue 23: every row at least 50x the paper in CLI wall time

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The recipe's `stitch = W mm by H mm`, or an empty optional when it has none.
std::optional<std::pair<double, double>> recipe_stitch(const Row& r) {
  static const std::regex stitch(R"(stitch\s*=\s*([0-9.]+)\s*mm\s+by\s+([0-9.]+)\s*mm)");
  const std::string text = read_text(g_root + "/examples/table1/" + r.recipe + ".weave");
  std::smatch m;
  if (!std::regex_search(text, m, stitch)) return std::nullopt;
  return std::pair{std::stod(m[1].str()), std::stod(m[2].str())};
}

compiler::SurfaceJob job_of(const Row& r, std::pair<double, double> stitch, const std::string& mesh_override = {}) {
  compiler::SurfaceJob job;
  job.piece = r.recipe;
  job.surface.kind = r.kind;
  if (r.kind == compiler::SurfaceKind::hemisphere) {
    job.surface.params["radius"] = r.size;
  } else {
    job.surface.path = mesh_override.empty() ? g_root + "/examples/meshes/" + r.mesh : mesh_override;
    job.surface.mm_per_unit = r.size;
  }
  job.surface.where = {g_root + "/examples/table1/" + r.recipe + ".weave", 6, 3};
  job.source.kind = compiler::SourceKind::plane;
  job.source.normal = {1, 0, 0};
  job.source.point = {r.plane_x, 0, 0};
  job.auto_darts = r.darts;
  job.stitch_width_mm = stitch.first;
  job.stitch_height_mm = stitch.second;
  return job;
}

struct Measure {
  bool ok = false;
  std::string error;
  int weft = 0, warp = 0;
  double total_ms = 0, weaving_ms = 0, wcode_ms = 0;
  std::vector<std::pair<std::string, double>> passes;
  double worst_warp_mm = 0, column_excess = 0;
  double worst_warp_stitches = 0, long_warps = 0, long_within = 0;  // per-warp fidelity (issue 10)
  long peak_kb = 0;
};

Measure failure(std::string why) {
  Measure m;
  m.error = std::move(why);
  return m;
}

/// In a child process (so that the peak RSS is this row's): compile `reps` times, keep the fastest.
Measure measure_in_child(const compiler::SurfaceJob& job, int reps) {
  int fd[2];
  if (pipe(fd) != 0) return failure("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    std::string out;
    try {
      Measure best;
      for (int k = 0; k < reps; ++k) {
        Measure m;
        const auto t0 = Clock::now();
        const auto res = compiler::compile_surface(job);
        const auto t1 = Clock::now();
        const auto& W = res.weaving;  // built from the stitch mesh by the pipeline's `weaving` pass
        const auto t2 = Clock::now();
        wcode::JobInfo info;
        info.piece = job.piece;
        info.machine_warps = W.cols();
        info.stitch_width_mm = job.stitch_width_mm;
        info.stitch_height_mm = job.stitch_height_mm;
        const std::string text = wcode::write_wcode(wcode::make_program(W, info));
        const auto t3 = Clock::now();
        m.ok = !text.empty();
        m.weft = res.map.rows() + 1;
        m.warp = res.map.cols() + 1;
        m.weaving_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
        m.wcode_ms = std::chrono::duration<double, std::milli>(t3 - t2).count();
        m.total_ms = std::chrono::duration<double, std::milli>(t3 - t0).count();
        for (const auto& t : res.timings) m.passes.emplace_back(t.pass, t.ms);
        m.worst_warp_mm = res.stats.count("worst_warp_error_mm") ? res.stats.at("worst_warp_error_mm") : 0;
        m.column_excess = res.stats.count("worst_column_excess") ? res.stats.at("worst_column_excess") : 0;
        m.worst_warp_stitches = res.stats.at("worst_warp_error_stitches");
        m.long_warps = res.stats.at("warps_20mm");
        m.long_within = res.stats.at("warps_20mm_within_one_stitch");
        if (k == 0 || m.total_ms < best.total_ms) best = m;
      }
      out = fmt::format("ok {} {} {} {} {} {} {} {} {} {}", best.weft, best.warp, best.total_ms, best.weaving_ms,
                        best.wcode_ms, best.worst_warp_mm, best.column_excess, best.worst_warp_stitches,
                        best.long_warps, best.long_within);
      for (const auto& [p, ms] : best.passes) out += fmt::format(" {}={}", p, ms);
    } catch (const std::exception& e) {
      out = std::string("error ") + e.what();
      std::replace(out.begin(), out.end(), '\n', ' ');
    }
    out += "\n";
    (void)!write(fd[1], out.data(), out.size());
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  Measure m;
  m.peak_kb = ru.ru_maxrss;
  std::istringstream s(text);
  std::string tag;
  s >> tag;
  if (tag != "ok") {
    m.error = text.size() > 6 ? text.substr(6) : "child crashed";
    while (!m.error.empty() && m.error.back() == '\n') m.error.pop_back();
    return m;
  }
  m.ok = true;
  s >> m.weft >> m.warp >> m.total_ms >> m.weaving_ms >> m.wcode_ms >> m.worst_warp_mm >> m.column_excess >>
      m.worst_warp_stitches >> m.long_warps >> m.long_within;
  std::string kv;
  while (s >> kv) {
    const auto eq = kv.find('=');
    m.passes.emplace_back(kv.substr(0, eq), std::stod(kv.substr(eq + 1)));
  }
  return m;
}

struct CliRun {
  bool ok = false;
  double s = 0;
  long peak_kb = 0;
  std::string error;
};

/// `weave compile RECIPE -o DIR --no-predict` as a user runs it: wall time from fork to exit and the
/// child's peak RSS. The Table 1 comparison times the paper's part: the shape prediction
/// (docs/predict.md), which the paper does not have, is left out; `predict` times it too (its own column).
CliRun time_cli(const std::string& weave, const std::string& recipe, const std::string& dir, bool predict = false) {
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(weave.c_str(), weave.c_str(), "compile", recipe.c_str(), "-o", dir.c_str(), predict ? "--predict" : "--no-predict",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  CliRun r;
  r.s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.peak_kb = ru.ru_maxrss;
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!r.ok) r.error = fmt::format("fails (exit {})", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  return r;
}

/// The vest front refined to about a million triangles: each triangle split into n x n.
std::string refined_mesh(const std::string& src, int n, const std::string& dst) {
  std::ifstream in(src);
  std::vector<std::array<double, 3>> V;
  std::vector<std::array<int, 3>> F;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      std::array<double, 3> p{};
      s >> p[0] >> p[1] >> p[2];
      V.push_back(p);
    } else if (tag == "f") {
      std::array<int, 3> f{};
      for (int& x : f) {
        std::string tok;
        s >> tok;
        x = std::stoi(tok.substr(0, tok.find('/'))) - 1;
      }
      F.push_back(f);
    }
  }
  // Grid point (i, j) of triangle (a, b, c): a + i/n (b - a) + j/n (c - a); points on edges shared.
  std::unordered_map<long long, int> edge_pt;
  std::vector<std::array<double, 3>> out = V;
  auto lerp = [&](int a, int b, double t) {
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k) p[static_cast<std::size_t>(k)] = V[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] * (1 - t) + V[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)] * t;
    return p;
  };
  auto on_edge = [&](int a, int b, int k) {  // k-th of n-1 inner points from a to b
    const int lo = std::min(a, b), hi = std::max(a, b), kk = a < b ? k : n - k;
    const long long key = (static_cast<long long>(lo) * 2000003LL + hi) * 64 + kk;
    auto it = edge_pt.find(key);
    if (it != edge_pt.end()) return it->second;
    out.push_back(lerp(lo, hi, static_cast<double>(kk) / n));
    edge_pt.emplace(key, static_cast<int>(out.size()) - 1);
    return static_cast<int>(out.size()) - 1;
  };
  std::vector<std::array<int, 3>> G;
  G.reserve(F.size() * static_cast<std::size_t>(n * n));
  std::vector<int> idx(static_cast<std::size_t>((n + 1) * (n + 1)));
  for (const auto& f : F) {
    const int a = f[0], b = f[1], c = f[2];
    auto at = [&](int i, int j) -> int& { return idx[static_cast<std::size_t>(i * (n + 1) + j)]; };
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        int v;
        if (i == 0 && j == 0) v = a;
        else if (i == n) v = b;
        else if (j == n) v = c;
        else if (j == 0) v = on_edge(a, b, i);
        else if (i == 0) v = on_edge(a, c, j);
        else if (i + j == n) v = on_edge(b, c, j);
        else {
          std::array<double, 3> p{};
          for (int k = 0; k < 3; ++k)
            p[static_cast<std::size_t>(k)] = V[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] +
                                              (V[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)] - V[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)]) * i / n +
                                              (V[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] - V[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)]) * j / n;
          out.push_back(p);
          v = static_cast<int>(out.size()) - 1;
        }
        at(i, j) = v;
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        G.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < n) G.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  std::FILE* f = std::fopen(dst.c_str(), "wb");
  if (!f) return "cannot write " + dst;
  fmt::print(f, "# {} refined {}x{} per triangle: {} vertices, {} faces\n", src, n, n, out.size(), G.size());
  for (const auto& p : out) fmt::print(f, "v {:.7g} {:.7g} {:.7g}\n", p[0], p[1], p[2]);
  for (const auto& t : G) fmt::print(f, "f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
  std::fclose(f);
  return fmt::format("{} faces", G.size());
}

std::string pass_summary(const std::vector<std::pair<std::string, double>>& passes, double weaving_ms, double wcode_ms) {
  std::string s;
  for (const auto& [p, ms] : passes) s += fmt::format("{}{} {:.1f}", s.empty() ? "" : ", ", p, ms);
  s += fmt::format(", weaving map {:.1f}, W-code {:.1f}", weaving_ms, wcode_ms);
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/// Every run of one row: in process, CLI (and the CLI of a second binary to compare with).
struct Runs {
  std::string error;
  std::vector<Measure> in;
  std::vector<CliRun> cli, before, predicted;  ///< predicted: `weave compile --predict`
  double in_s() const {
    std::vector<double> v;
    for (const auto& m : in) v.push_back(m.total_ms / 1000);
    return median(v);
  }
  static double med(const std::vector<CliRun>& rs) {
    std::vector<double> v;
    for (const auto& r : rs) v.push_back(r.s);
    return median(v);
  }
  static long peak(const std::vector<CliRun>& rs) {
    long p = 0;
    for (const auto& r : rs) p = std::max(p, r.peak_kb);
    return p;
  }
  long in_peak() const {
    long p = 0;
    for (const auto& m : in) p = std::max(p, m.peak_kb);
    return p;
  }
  /// Median time of each pass over the in-process runs, in the order of the first run.
  std::vector<std::pair<std::string, double>> passes() const {
    std::vector<std::pair<std::string, double>> out;
    if (in.empty()) return out;
    for (const auto& [name, ms0] : in.front().passes) {
      std::vector<double> v;
      for (const auto& m : in)
        for (const auto& [n, ms] : m.passes)
          if (n == name) v.push_back(ms);
      out.emplace_back(name, median(v));
    }
    return out;
  }
  double med_of(double Measure::*f) const {
    std::vector<double> v;
    for (const auto& m : in) v.push_back(m.*f);
    return median(v);
  }
};

/// One round for one row: in process, then the CLI, then the binary compared with.
void run_once(Runs& runs, const compiler::SurfaceJob& job, const std::string& weave, const std::string& before,
              const std::string& recipe, const fs::path& dir) {
  if (!runs.error.empty()) return;
  Measure m = measure_in_child(job, 1);
  if (!m.ok) {
    runs.error = m.error.empty() ? "child crashed" : m.error;
    return;
  }
  runs.in.push_back(std::move(m));
  fs::create_directories(dir);
  for (auto [exe, out] : {std::pair{&weave, &runs.cli}, std::pair{&before, &runs.before}}) {
    if (exe->empty()) continue;
    CliRun c = time_cli(*exe, recipe, dir.string());
    if (!c.ok && out == &runs.cli) runs.error = "`weave compile " + recipe + "` " + c.error;
    out->push_back(c);
  }
  if (runs.error.empty()) runs.predicted.push_back(time_cli(weave, recipe, dir.string(), /*predict=*/true));
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_path, weave_exe, before_exe, only;
  int rounds = 5;
  bool big = true;
  g_root = WEAVE_SOURCE_ROOT;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out_path = argv[++i];
    else if (a == "--weave" && i + 1 < argc) weave_exe = argv[++i];
    else if (a == "--before" && i + 1 < argc) before_exe = argv[++i];
    else if ((a == "--rounds" || a == "--reps") && i + 1 < argc) rounds = std::max(1, std::atoi(argv[++i]));
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--no-big") big = false;
    else {
      std::fprintf(stderr, "usage: weave_bench [--out results.md] [--weave build/weave] [--before OTHER/weave] "
                           "[--rounds 5] [--only NAME] [--no-big]\n");
      return 2;
    }
  }
  const bench::Machine machine = bench::this_machine();
  const double load_before = bench::load_now();
  const fs::path tmp = fs::temp_directory_path() / fmt::format("weave_bench_{}", getpid());
  fs::create_directories(tmp);

  std::vector<const Row*> rows;
  std::vector<Runs> runs;
  std::vector<compiler::SurfaceJob> jobs;
  for (const Row& r : kRows) {
    if (!only.empty() && r.recipe.find(only) == std::string::npos) continue;
    rows.push_back(&r);
    runs.emplace_back();
    const auto stitch = recipe_stitch(r);
    if (!stitch) runs.back().error = "recipe " + r.recipe + ".weave has no `stitch = W mm by H mm`";
    jobs.push_back(job_of(r, stitch.value_or(std::pair{2.0, 1.0})));
  }
  // The big row: the vest front refined 6 x 6 per triangle, with a recipe pointing at it.
  std::string made, big_recipe;
  Runs big_runs;
  compiler::SurfaceJob big_job;
  if (big && (only.empty() || only == "big")) {
    const std::string mesh = (tmp / "mannequin_front_1m.obj").string();
    made = refined_mesh(g_root + "/examples/meshes/mannequin_front.obj", 6, mesh);
    std::string text = read_text(g_root + "/examples/table1/vest_front_71.weave");
    const std::string from = "\"../meshes/mannequin_front.obj\"";
    if (auto at = text.find(from); at != std::string::npos) text.replace(at, from.size(), "\"" + mesh + "\"");
    else big_runs.error = "vest_front_71.weave does not name ../meshes/mannequin_front.obj";
    big_recipe = (tmp / "vest_front_1m.weave").string();
    std::ofstream(big_recipe) << text;
    const auto stitch = recipe_stitch(kRows[2]);
    big_job = job_of(kRows[2], stitch.value_or(std::pair{2.0, 1.16}), mesh);
    if (!stitch) big_runs.error = "vest_front_71.weave has no stitch";
  }
  // Alternating rounds: every row once per round, so that a burst of load on the shared machine
  // spreads over all rows instead of spoiling one.
  // The reference workload runs once per round too, so that it sees the same load as the rows.
  std::vector<double> reference;
  double checksum = 0;
  for (int k = 0; k < rounds; ++k) {
    reference.push_back(bench::reference_seconds(&checksum));
    for (std::size_t i = 0; i < rows.size(); ++i)
      run_once(runs[i], jobs[i], weave_exe, before_exe, g_root + "/examples/table1/" + rows[i]->recipe + ".weave",
               tmp / rows[i]->recipe);
    if (!big_recipe.empty()) run_once(big_runs, big_job, weave_exe, before_exe, big_recipe, tmp / "big");
    std::fprintf(stderr, "weave_bench: round %d of %d done\n", k + 1, rounds);
  }

  const double ref = median(reference);
  const double load_after = bench::load_now();
  std::string md =
      "| Row | weft x warp (ours) | paper | off | paper Knit Map + W-Code (s) | CLI wall (s) | CLI / reference | speed-up (CLI) | "
      "in process (s) | speed-up (in process) | peak MB (CLI) | CLI wall with --predict (s) |" +
      std::string(before_exe.empty() ? "" : " CLI before (s) | before / after |") +
      " warps >= 20 mm within one stitch | worst warp (stitches) | per pass, in process (ms) |\n|---|---|---|---|---|---|---|---|---|---|---|---|" +
      std::string(before_exe.empty() ? "" : "---|---|") + "---|---|---|\n";
  int rows_run = 0, rows_met = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = *rows[i];
    const Runs& R = runs[i];
    const double paper = r.paper_knit_s + r.paper_wcode_s;
    if (!R.error.empty() || R.in.empty()) {
      const std::string why = R.error.size() > 200 ? R.error.substr(0, 200) + " ..." : R.error;
      md += fmt::format("| {} | - | {} x {} | - | {:.2f} | fails: {} |\n", r.name, r.paper_weft, r.paper_warp, paper, why);
      continue;
    }
    const Measure& m = R.in.front();
    const double off = std::max(std::abs(m.weft - r.paper_weft) / double(r.paper_weft),
                                std::abs(m.warp - r.paper_warp) / double(r.paper_warp)) * 100;
    const double cli = R.cli.empty() ? 0 : Runs::med(R.cli);
    ++rows_run;
    if (cli > 0 && paper / cli >= kGoal) ++rows_met;
    md += fmt::format("| {} | {} x {} | {} x {} | {:.1f} % | {:.2f} | {} | {} | {} | {:.3f} | {:.1f}x | {} |", r.name, m.weft,
                      m.warp, r.paper_weft, r.paper_warp, off, paper, cli > 0 ? fmt::format("{:.3f}", cli) : "-",
                      cli > 0 ? fmt::format("{:.2f}", cli / ref) : "-", cli > 0 ? fmt::format("{:.1f}x", paper / cli) : "-", R.in_s(), paper / R.in_s(),
                      R.cli.empty() ? "-" : fmt::format("{:.0f}", Runs::peak(R.cli) / 1024.0));
    const bool predicted = !R.predicted.empty() && std::all_of(R.predicted.begin(), R.predicted.end(), [](const CliRun& c) { return c.ok; });
    md += predicted ? fmt::format(" {:.3f} |", Runs::med(R.predicted)) : std::string(" fails |");
    if (!before_exe.empty()) {
      const double b = Runs::med(R.before);
      md += fmt::format(" {:.3f} | {:.2f} |", b, cli > 0 ? b / cli : 0.0);
    }
    md += fmt::format(" {:.0f}/{:.0f} | {:.1f} | {} |\n", m.long_within, m.long_warps, m.worst_warp_stitches,
                      pass_summary(R.passes(), R.med_of(&Measure::weaving_ms), R.med_of(&Measure::wcode_ms)));
    std::fputs(md.substr(md.rfind("\n| ") + 1).c_str(), stdout);
  }
  std::string big_line;
  if (!big_recipe.empty()) {
    if (big_runs.error.empty() && !big_runs.in.empty()) {
      const Measure& m = big_runs.in.front();
      big_line = fmt::format(
          "Vest-Front refined to {} (6 x 6 per triangle, `vest_front_71.weave` pointed at it): {} x {} threads; "
          "CLI wall {} ({} references), peak {} (goal < 0.5 s, < 300 MB){}; in process {:.3f} s, peak {:.0f} MB; per pass, in process "
          "(ms): {}\n",
          made, m.weft, m.warp, big_runs.cli.empty() ? "-" : fmt::format("{:.3f} s", Runs::med(big_runs.cli)),
          big_runs.cli.empty() ? "-" : fmt::format("{:.2f}", Runs::med(big_runs.cli) / ref),
          big_runs.cli.empty() ? "-" : fmt::format("{:.0f} MB", Runs::peak(big_runs.cli) / 1024.0),
          big_runs.before.empty() ? "" : fmt::format(" (before: {:.3f} s, {:.0f} MB)", Runs::med(big_runs.before),
                                                     Runs::peak(big_runs.before) / 1024.0),
          big_runs.in_s(), big_runs.in_peak() / 1024.0,
          pass_summary(big_runs.passes(), big_runs.med_of(&Measure::weaving_ms), big_runs.med_of(&Measure::wcode_ms)));
    } else {
      big_line = fmt::format("Vest-Front refined to {}: fails: {}\n", made, big_runs.error);
    }
    std::fputs(big_line.c_str(), stdout);
  }
  fs::remove_all(tmp);
  const std::string verdict = fmt::format("Goal >= {:.0f}x faster than the paper per row in CLI wall time (at load < 1.5): met on {} of {} rows.\n",
                                          kGoal, rows_met, rows_run);
  const std::string machine_text = fmt::format(
      "Machine: {}. Reference workload (bench/machine.hpp: Dijkstra over a fixed 512 x 512 grid, one core, no weave "
      "code; median of one run per round): {:.1f} ms. \"CLI / reference\" is the CLI wall divided by it, comparable "
      "across machines and loads.\n",
      bench::machine_line(machine, load_before, load_after), ref * 1000);
  std::fputs(machine_text.c_str(), stdout);
  std::fputs(verdict.c_str(), stdout);
  if (!out_path.empty()) {
    std::ofstream o(out_path);
    const std::time_t now = std::time(nullptr);
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    o << "# Benchmark results\n\n" << when << ". " << machine_text << "\nMade by `make bench` (= `scripts/bench build`"
      << (before_exe.empty() ? "" : ", with `--before " + before_exe + "`") << "). Medians of " << rounds
      << " alternating rounds (each round runs every row once: in a fresh child process, then `weave compile RECIPE -o "
         "TMP --no-predict` as a user runs it, then with `--predict`: the shape prediction, docs/predict.md, which the paper "
         "does not have). CLI wall = fork to exit of `weave compile`, every output written; peak MB = that "
         "process's getrusage maxrss (the largest of the rounds). In process = compile_surface (every pass from reading "
         "the surface to the weaving map and lengths) + extended W-code text. The stitch size of each row is read from "
         "its recipe. The paper's times are Python on a Ryzen 7 5800X.\n\n"
      << md << "\n" << verdict << "\n" << big_line;
  }
  return 0;
}
