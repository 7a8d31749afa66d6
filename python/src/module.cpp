// `import weave`: compile recipes, check and run W-code from Python, over weave::lang, pipeline, wcode and runtime.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "weave/diag/atomic_file.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/diag/read_input.hpp"
#include "weave/hal/backends.hpp"
#include "weave/hal/profile.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"
#include "weave/runtime/console.hpp"
#include "weave/runtime/executor.hpp"
#include "weave/runtime/load.hpp"
#include "weave/runtime/report.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace weave;

namespace {

/// weave.RecipeError, set at import.
PyObject* g_recipe_error = nullptr;

py::object json_to_python(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::list diagnostics_list(const diag::Diagnostics& diags) {
  py::list out;
  for (const diag::Diagnostic& d : diags.items()) {
    py::dict x;
    x["severity"] = d.severity == diag::Severity::error ? "error" : d.severity == diag::Severity::warning ? "warning" : "note";
    x["file"] = d.where.file;
    x["line"] = d.where.line;
    x["column"] = d.where.column;
    x["message"] = d.message;
    out.append(x);
  }
  return out;
}

/// Raises weave.RecipeError (the translator registered at import): str() is the printed diagnostics
/// (file:line:col: error: ...), `.diagnostics` the list of dicts.
[[noreturn]] void raise_user_error(const diag::UserError& e) { throw e; }

/// Runs `f` without the GIL, turning a UserError into weave.RecipeError once the GIL is back.
template <class F>
auto without_gil(F&& f) -> decltype(f()) {
  std::optional<diag::UserError> failed;
  std::optional<decltype(f())> result;
  {
    py::gil_scoped_release release;
    try {
      result.emplace(f());
    } catch (const diag::UserError& e) {
      failed.emplace(e);
    }
  }
  if (failed) raise_user_error(*failed);
  return std::move(*result);
}

/// One compiled piece. The maps are NumPy views on the job's own buffers (one byte per cell,
/// the .knit / weaving-map characters, dtype S1), made once: reading them copies nothing.
struct Job {
  pipeline::PieceOutput out;
  std::string report_text;
  std::vector<char> knit_cells, weaving_cells;  // row-major, row 1 first

  const std::string& file(const std::string& suffix) const {
    for (std::size_t k = 0; k < out.files.size(); ++k)
      if (out.files[k].size() >= suffix.size() && out.files[k].compare(out.files[k].size() - suffix.size(), suffix.size(), suffix) == 0)
        return out.contents[k];
    throw py::key_error("no " + suffix + " for piece " + out.piece);
  }
};

py::array cells_view(const std::vector<char>& cells, int rows, int cols, py::handle owner) {
  return py::array(py::dtype("S1"), {static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)},
                   {static_cast<py::ssize_t>(cols), static_cast<py::ssize_t>(1)}, cells.data(), owner);
}

std::shared_ptr<Job> make_job(pipeline::PieceOutput out) {
  auto job = std::make_shared<Job>();
  job->out = std::move(out);
  const wcode::KnitMap& k = job->out.knit_map;
  for (int i = 1; i <= k.rows(); ++i)
    for (int j = 1; j <= k.cols(); ++j) job->knit_cells.push_back(static_cast<char>(k.at(i, j)));
  const wcode::WeavingMap& w = job->out.weaving_map;
  for (int i = 1; i <= w.rows(); ++i)
    for (int j = 1; j <= w.cols(); ++j) job->weaving_cells.push_back(static_cast<char>(w.at(i, j)));
  return job;
}

/// The stdlib installed with this module: <prefix>/lib/python3/dist-packages/weave*.so ->
/// <prefix>/share/weave/stdlib, when there; else "" (lang's lookup: $WEAVE_STDLIB, ...).
std::string installed_stdlib() {
  Dl_info info{};
  if (!::dladdr(reinterpret_cast<void*>(&json_to_python), &info) || !info.dli_fname) return "";
  const fs::path dir = fs::path(info.dli_fname).parent_path();  // dist-packages
  const fs::path stdlib = dir.parent_path().parent_path().parent_path() / "share" / "weave" / "stdlib";
  std::error_code ec;
  return fs::is_directory(stdlib, ec) ? stdlib.string() : "";
}

/// Text when it has a newline or is not an existing file; else a path.
bool is_text(const std::string& s) {
  std::error_code ec;
  return s.find('\n') != std::string::npos || !fs::is_regular_file(s, ec);
}

std::vector<std::shared_ptr<Job>> compile(const std::string& path_or_text, const std::optional<std::string>& piece,
                                          const std::optional<std::string>& stdlib, bool predict, const py::kwargs& overrides) {
  std::optional<double> stitch_height;
  for (const auto& [key, value] : overrides) {
    const std::string k = py::str(key);
    if (k != "stitch_height_mm")
      throw py::type_error(fmt::format("compile() got an unknown override `{}`; the overrides are: stitch_height_mm", k));
    const double h = value.cast<double>();
    if (!(h > 0) || !std::isfinite(h))
      throw py::value_error(fmt::format("stitch_height_mm must be a number greater than 0, not {}", h));
    stitch_height = h;
  }
  lang::LoadOptions load;
  if (stdlib) load.stdlib_dir = *stdlib;
  else if (const char* env = std::getenv("WEAVE_STDLIB"); !env || !*env) load.stdlib_dir = installed_stdlib();
  pipeline::CompileOptions options;
  options.predict = predict;  // off unless asked for, unlike `weave compile` (docs/predict.md, "On by default")
  if (piece) options.piece = load.piece = *piece;
  const bool text = is_text(path_or_text);
  pipeline::CompileResult r = without_gil([&] {
    lang::Recipe recipe = text ? lang::analyze_text("<text>", path_or_text, load) : lang::load_recipe(path_or_text, load);
    if (stitch_height)
      for (auto& p : recipe.pieces) p.stitch_height_mm = *stitch_height;
    return pipeline::compile(recipe, options, /*write=*/false);
  });
  if (!r.warnings.empty()) {
    const std::string text_warnings = r.warnings.str();
    if (PyErr_WarnEx(PyExc_UserWarning, text_warnings.c_str(), 1) < 0) throw py::error_already_set();
  }
  std::vector<std::shared_ptr<Job>> jobs;
  for (auto& p : r.pieces) jobs.push_back(make_job(std::move(p)));
  return jobs;
}

/// `weave check`: validation, then the simulator's dry run; the weave-check-1 dictionary.
py::dict check(const std::string& path_or_text, std::optional<int> machine_warps) {
  const bool text = is_text(path_or_text);
  struct Out {
    wcode::CheckResult r;
    std::optional<runtime::DryRun> dry;
    diag::Diagnostics dry_diags;
  };
  Out o = without_gil([&] {
    auto src = text ? std::make_shared<const diag::SourceFile>("<text>", path_or_text) : diag::SourceFile::load(path_or_text, diag::InputKind::wcode);
    wcode::CheckOptions opt;
    if (machine_warps) opt.machine_warps = *machine_warps;
    Out x{wcode::check_wcode(*src, opt), std::nullopt, {}};
    if (x.r.ok()) {
      try {
        x.dry = runtime::dry_run_program(x.r.program, src, x.r.summary.machine_warps);
      } catch (const diag::UserError& e) {
        x.dry_diags = e.diagnostics();
      }
    }
    return x;
  });
  diag::Diagnostics all = o.r.diagnostics;
  all.append(o.dry_diags);
  py::dict j;
  j["ok"] = o.r.ok() && o.dry.has_value();
  if (o.r.ok()) {
    j["rows"] = o.r.summary.rows;
    j["warps"] = o.r.summary.warps;
    j["machine_warps"] = o.r.summary.machine_warps;
  }
  if (o.dry) {
    py::dict d;
    d["machine"] = o.dry->machine;
    d["rows"] = o.dry->rows;
    d["estimated_minutes"] = o.dry->estimated_minutes;
    d["warp_min_mm"] = o.dry->warp_min_mm;
    d["warp_max_mm"] = o.dry->warp_max_mm;
    d["weft_mm"] = o.dry->weft_mm;
    j["dry_run"] = d;
  }
  j["diagnostics"] = diagnostics_list(all);
  return j;
}

/// `weave run FILE --backend B --yes`: the run report (the --report JSON) as a dictionary. Pauses
/// are confirmed automatically; a run that stops on bad input raises RecipeError.
py::object run(const std::string& path_or_text, const std::string& backend, std::optional<int> machine_warps,
               const std::optional<std::string>& profile, const std::string& device) {
  std::string path = path_or_text;
  std::string temp;
  if (is_text(path_or_text)) {
    char name[] = "/tmp/weave-python-XXXXXX.wcode";
    const int fd = ::mkstemps(name, 6);
    if (fd < 0) throw std::runtime_error("cannot create a temporary W-code file");
    ::close(fd);
    temp = path = name;
    diag::write_file_atomic(path, path_or_text);
  }
  struct Remove {
    std::string p;
    ~Remove() {
      if (!p.empty()) ::unlink(p.c_str());
    }
  } remove{temp};
  const std::string report = without_gil([&] {
    hal::Profile prof = profile ? hal::Profile::load(*profile) : hal::Profile::prototype();
    runtime::MachineChoice choice;
    if (machine_warps) choice.warps = *machine_warps;
    else if (!profile && hal::default_warps(backend) > 0) choice.warps = hal::default_warps(backend);
    choice.profile_fixed = profile.has_value();
    runtime::Job job = runtime::load_job_for_machine(path, prof, choice, nullptr);
    hal::BackendOptions bo;
    bo.device = device;
    std::unique_ptr<hal::Machine> machine = hal::open_backend(backend, prof, bo);
    std::atomic<int> interrupts{0};
    runtime::ConsoleOperator op(/*auto_continue=*/true, interrupts, stderr, nullptr, /*quiet=*/true);
    runtime::Executor ex(job, *machine, nullptr, &op);
    ex.interrupts = &interrupts;
    ex.run();
    return runtime::report_json(ex, *machine, "");
  });
  return json_to_python(report);
}

}  // namespace

PYBIND11_MODULE(weave, m) {
  m.doc() = "weave: compile 3D surface-weaving recipes into W-code, check it and run it (docs/install.md)";
  py::module_::import("numpy");
  static py::exception<diag::UserError> recipe_error(m, "RecipeError");
  g_recipe_error = recipe_error.ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const diag::UserError& e) {
      py::object err = py::reinterpret_borrow<py::object>(g_recipe_error)(e.diagnostics().str());
      err.attr("diagnostics") = diagnostics_list(e.diagnostics());
      PyErr_SetObject(g_recipe_error, err.ptr());
    }
  });

  py::class_<Job, std::shared_ptr<Job>>(m, "Job", "one compiled piece")
      .def_property_readonly("piece", [](const Job& j) { return j.out.piece; })
      .def_property_readonly("wcode", [](const Job& j) { return j.file(".wcode"); }, "the W-code text (extended)")
      .def_property_readonly("knit", [](const Job& j) { return j.file(".knit"); }, "the knitting map as .knit text")
      .def_property_readonly("report", [](const Job& j) { return json_to_python(j.file(".report.json")); },
                             "the compile report (.report.json) as a dict")
      .def_property_readonly("knit_map",
                             [](py::object self) {
                               const Job& j = self.cast<const Job&>();
                               return cells_view(j.knit_cells, j.out.knit_map.rows(), j.out.knit_map.cols(), self);
                             },
                             "K: N x M array (dtype S1) of b'.', b'#', b'>', b'<'; row 0 is the first woven")
      .def_property_readonly("weaving_map",
                             [](py::object self) {
                               const Job& j = self.cast<const Job&>();
                               return cells_view(j.weaving_cells, j.out.weaving_map.rows(), j.out.weaving_map.cols(), self);
                             },
                             "W: (N + 1) x warps array (dtype S1) of b'g', b'm', b'b'")
      .def_property_readonly("warp_lengths_mm",
                             [](const Job& j) {
                               const nlohmann::json r = nlohmann::json::parse(j.file(".report.json"));
                               std::vector<double> v;
                               for (const auto& w : r.at("warps")) v.push_back(w.at("length_mm").get<double>());
                               return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
                             },
                             "each warp's length in mm, as the report gives it")
      .def_property_readonly("files", [](const Job& j) {
        std::vector<std::string> names;
        for (const auto& f : j.out.files) names.push_back(fs::path(f).filename().string());
        return names;
      })
      .def("write",
           [](const Job& j, const std::string& dir) {
             diag::OutputFiles files(/*create_folders=*/true);
             std::vector<std::string> paths;
             for (std::size_t k = 0; k < j.out.files.size(); ++k) {
               paths.push_back((fs::path(dir) / fs::path(j.out.files[k]).filename()).string());
               files.stage(paths.back(), j.out.contents[k]);
             }
             files.commit();
             return paths;
           },
           py::arg("dir"),
           "writes DIR/<piece>.wcode, .knit, ... (all or nothing), as `weave compile -o DIR` (--no-predict unless compiled "
           "with predict=True)")
      .def("__repr__", [](const Job& j) {
        return fmt::format("<weave.Job {}: {} warps x {} rows>", j.out.piece, j.out.warp_threads, j.out.weft_rows);
      });

  m.def("compile", &compile, py::arg("path_or_text"), py::arg("piece") = py::none(), py::arg("stdlib") = py::none(),
        py::arg("predict") = false,
        "compile a recipe (a path, or the text) into a list of Job; predict=True adds the shape prediction (off by "
        "default, unlike `weave compile`); overrides: stitch_height_mm=H. Raises RecipeError.");
  m.def("check", &check, py::arg("path_or_text"), py::arg("machine_warps") = py::none(),
        "validate W-code (a path, or the text) and dry-run it: a dict as `weave check --json`");
  m.def("run", &run, py::arg("path_or_text"), py::arg("backend") = "sim", py::arg("machine_warps") = py::none(),
        py::arg("profile") = py::none(), py::arg("device") = "",
        "run W-code on a backend, pauses confirmed: the run report as `weave run --yes --report` writes it");
  m.attr("__version__") = WEAVE_VERSION;
}
