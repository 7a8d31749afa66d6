// Builds the extended W-code IR from a weaving map; the colour -> bit rules of Sec. 4.2 live here.
#include "weave/wcode/make_program.hpp"

#include <algorithm>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace weave::wcode {

namespace {

std::string mm(double v) { return fmt::format("{}", v); }

Directive directive(std::string name, std::vector<std::pair<std::string, std::string>> args) {
  return Directive{std::move(name), std::move(args), 0};
}

Instruction op(Op o) {
  Instruction in;
  in.op = o;
  return in;
}

}  // namespace

Program make_program(const WeavingMap& w, const JobInfo& job) {
  const int rows = w.rows();
  const int warps = w.cols();
  WEAVE_ASSERT(rows >= 2 && warps >= 2, "a weaving map from a knitting map has at least 2 rows and 2 columns");
  WEAVE_ASSERT(job.warp_materials.empty() || static_cast<int>(job.warp_materials.size()) == warps,
               fmt::format("warp_materials has {} entries for {} warps", job.warp_materials.size(), warps));
  WEAVE_ASSERT(job.row_weft_length_mm.empty() || static_cast<int>(job.row_weft_length_mm.size()) == rows,
               fmt::format("row_weft_length_mm has {} entries for {} rows", job.row_weft_length_mm.size(), rows));
  for (const auto& in : job.inlays)
    WEAVE_ASSERT(in.after_row >= 0 && in.after_row < rows,
                 fmt::format("in-lay after row {} of {}", in.after_row, rows));
  for (double v : job.row_weft_length_mm) WEAVE_ASSERT(v >= 0, "weft lengths are >= 0");
  WEAVE_ASSERT(job.row_turns.empty() || static_cast<int>(job.row_turns.size()) == rows,
               fmt::format("row_turns has {} entries for {} rows", job.row_turns.size(), rows));
  for (const RowTurns& t : job.row_turns)
    WEAVE_ASSERT(t.first == 0 || (t.first <= t.last && t.last <= warps),
                 fmt::format("row turns {}..{} outside 1..{}", t.first, t.last, warps));

  Program p;
  auto& out = p.statements;
  out.emplace_back(directive("wcode", {{"version", std::to_string(kWcodeVersion)}}));
  for (const auto& c : job.comments) out.emplace_back(Comment{c, 0});
  {
    std::vector<std::pair<std::string, std::string>> a;
    if (!job.piece.empty()) a.emplace_back("piece", job.piece);
    if (!job.source.empty()) a.emplace_back("source", job.source);
    if (!a.empty()) out.emplace_back(directive("job", std::move(a)));
  }
  if (!job.machine_name.empty() || job.machine_warps > 0) {
    std::vector<std::pair<std::string, std::string>> a;
    if (!job.machine_name.empty()) a.emplace_back("name", job.machine_name);
    if (job.machine_warps > 0) a.emplace_back("warps", std::to_string(job.machine_warps));
    if (job.pitch_mm) a.emplace_back("pitch_mm", mm(*job.pitch_mm));
    if (job.stitch_height_min_mm) a.emplace_back("height_min_mm", mm(*job.stitch_height_min_mm));
    if (job.stitch_height_max_mm) a.emplace_back("height_max_mm", mm(*job.stitch_height_max_mm));
    out.emplace_back(directive("machine", std::move(a)));
  }
  for (const auto& d : job.header_directives) out.emplace_back(Directive{d.name, d.args, 0});
  if (job.stitch_width_mm || job.stitch_height_mm) {
    std::vector<std::pair<std::string, std::string>> a;
    if (job.stitch_width_mm) a.emplace_back("width_mm", mm(*job.stitch_width_mm));
    if (job.stitch_height_mm) a.emplace_back("height_mm", mm(*job.stitch_height_mm));
    out.emplace_back(directive("stitch", std::move(a)));
  }
  for (std::size_t j = 0; j < job.warp_materials.size(); ++j)
    if (!job.warp_materials[j].empty())
      out.emplace_back(directive("warp", {{"index", std::to_string(j + 1)}, {"material", job.warp_materials[j]}}));
  if (!job.weft_material.empty()) out.emplace_back(directive("weft", {{"material", job.weft_material}}));
  out.emplace_back(Comment{
      fmt::format("weaving map: {} rows x {} warps (knitting map {} x {})", rows, warps, rows - 1, warps - 1), 0});

  out.emplace_back(op(Op::init));
  for (int i = 1; i <= rows; ++i) {
    for (const auto& in : job.inlays)
      if (in.after_row == i - 1) out.emplace_back(directive("inlay", {{"material", in.material}}));
    {
      std::vector<std::pair<std::string, std::string>> a{{"index", std::to_string(i)}};
      if (!job.row_weft_length_mm.empty())
        a.emplace_back("length_mm", mm(job.row_weft_length_mm[static_cast<std::size_t>(i - 1)]));
      a.emplace_back("stitches", std::to_string(w.stitches(i)));
      if (!job.row_turns.empty() && job.row_turns[static_cast<std::size_t>(i - 1)].first > 0) {
        const RowTurns& t = job.row_turns[static_cast<std::size_t>(i - 1)];
        a.emplace_back("first", std::to_string(t.first));
        a.emplace_back("last", std::to_string(t.last));
      }
      out.emplace_back(directive("row", std::move(a)));
    }
    Instruction b = op(Op::lift), d = op(Op::shuttle);
    b.bits.resize(static_cast<std::size_t>(warps));
    for (int j = 1; j <= warps; ++j) b.bits[static_cast<std::size_t>(j - 1)] = w.at(i, j) == Weave::magenta ? 1 : 0;
    out.emplace_back(std::move(b));
    // C line k releases the warps with at least k stitch heights this row, so a warp pays out
    // releases(i, j) s_h; a row that holds every warp keeps its one all-zero C.
    for (int k = 1; k <= std::max(1, w.row_releases(i)); ++k) {
      Instruction c = op(Op::release);
      c.bits.resize(static_cast<std::size_t>(warps));
      for (int j = 1; j <= warps; ++j) c.bits[static_cast<std::size_t>(j - 1)] = w.releases(i, j) >= k ? 1 : 0;
      out.emplace_back(std::move(c));
    }
    d.direction = w.shuttle(i);
    out.emplace_back(std::move(d));
  }
  out.emplace_back(op(Op::end));

  CheckOptions opt;
  opt.machine_warps = std::max(warps, job.machine_warps);
  CheckResult r = check_program(p, opt, "<make_program>");
  WEAVE_ASSERT(r.ok(), "make_program produced W-code that does not check:\n" + r.diagnostics.str());
  return p;
}

Program lower_to_strict(const Program& p) {
  Program out;
  for (const auto& s : p.statements)
    if (std::holds_alternative<Instruction>(s)) out.statements.push_back(s);
  return out;
}

}  // namespace weave::wcode
