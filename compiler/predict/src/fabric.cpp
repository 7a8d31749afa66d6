// The fabric model from the W-code's bits: nodes per pick, warp segments per release, weft segments per row length.
#include "weave/predict/fabric.hpp"

#include <algorithm>
#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::predict {

using diag::Diagnostic;
using diag::Location;
using diag::Severity;
using diag::UserError;

Fabric fabric_of(const wcode::Program& program, const std::string& file) {
  Fabric f;
  const wcode::Directive* stitch = wcode::header_directive(program, "stitch");
  std::optional<double> sw, sh;
  if (stitch) {
    sw = stitch->number("width_mm");
    sh = stitch->number("height_mm");
  }
  if (!sw || !sh || *sw <= 0 || *sh <= 0)
    throw UserError(Diagnostic::at(Severity::error, Location{file, stitch ? stitch->line : 1, 0},
                                   "the prediction needs the stitch size: add `@stitch width_mm=W height_mm=H` before A "
                                   "(weave compile writes it)"));
  f.stitch_width_mm = *sw;
  f.stitch_height_mm = *sh;
  const std::vector<wcode::RowView> rows = wcode::rows_of(program);
  f.rows = static_cast<int>(rows.size());
  f.warps = rows.empty() ? 0 : static_cast<int>(rows.front().lift->bits.size());
  WEAVE_ASSERT(f.rows > 0 && f.warps > 0, "a checked program has rows and warps");
  f.node_at.assign(static_cast<std::size_t>(f.rows) * static_cast<std::size_t>(f.warps), -1);
  f.first_warp.assign(static_cast<std::size_t>(f.rows), 0);
  f.last_warp.assign(static_cast<std::size_t>(f.rows), 0);
  f.row_length_mm.assign(static_cast<std::size_t>(f.rows), 0.0);
  // Stitch heights warp j pays out before pick r: the row's C lines whose bit j is 1.
  std::vector<std::vector<int>> counts;
  counts.reserve(rows.size());
  for (const wcode::RowView& row : rows) counts.push_back(row.release_counts());
  auto released = [&](int r, int j) { return counts[static_cast<std::size_t>(r - 1)][static_cast<std::size_t>(j - 1)]; };

  for (int r = 1; r <= f.rows; ++r) {
    const wcode::RowView& row = rows[static_cast<std::size_t>(r - 1)];
    std::optional<double> length, turn_first, turn_last;
    const wcode::Directive* row_line = nullptr;
    for (const wcode::Directive* d : row.directives)
      if (d->name == "row") {
        length = d->number("length_mm");
        turn_first = d->number("first");
        turn_last = d->number("last");
        row_line = d;
      }
    if (!length)
      throw UserError(Diagnostic::at(Severity::error, Location{file, row.lift->line, 0},
                                     fmt::format("row {} has no `@row length_mm=`: the prediction reads each row's weft "
                                                 "length from it (weave compile writes one before every row)",
                                                 r)));
    f.row_length_mm[static_cast<std::size_t>(r - 1)] = *length;
    // The weft turns at @row first= / last= when the row says so (its releases outside are floats:
    // no node, their length goes to the warp's next segment); else at its first and last release.
    int first = 0, last = 0;
    if (turn_first && turn_last) {
      // Compared as read, so that a value past int is refused rather than cast.
      if (*turn_first < 1 || *turn_first > *turn_last || *turn_last > f.warps)
        throw UserError(Diagnostic::at(Severity::error, Location{file, row_line->line, 0},
                                       fmt::format("row {} turns at warps {}..{}, outside 1..{} or reversed: fix "
                                                   "`@row first= last=` (weave check names the key)",
                                                   r, *turn_first, *turn_last, f.warps)));
      first = static_cast<int>(*turn_first);
      last = static_cast<int>(*turn_last);
    } else {
      for (int j = 1; j <= f.warps; ++j)
        if (released(r, j) > 0) {
          if (!first) first = j;
          last = j;
        }
    }
    f.first_warp[static_cast<std::size_t>(r - 1)] = first;
    f.last_warp[static_cast<std::size_t>(r - 1)] = last;
    if (!first) continue;
    for (int j = first; j <= last; ++j) {
      f.node_at[static_cast<std::size_t>(r - 1) * static_cast<std::size_t>(f.warps) + static_cast<std::size_t>(j - 1)] =
          static_cast<int>(f.nodes.size());
      f.nodes.push_back({r, j});
    }
    // The weft of a row that turns at one warp (first == last) lies in no column: no segment.
    const int columns = last - first;
    for (int j = first; j < last; ++j)
      f.segments.push_back({f.node(r, j), f.node(r, j + 1), *length / columns, Thread::weft, j, r});
  }

  if (f.nodes.empty())
    throw UserError(Diagnostic::at(Severity::error, Location{file, rows.front().lift->line, 0},
                                   "no row of this W-code releases a warp (every C bit is 0): it weaves no fabric to "
                                   "predict"));

  // Warp segments: consecutive picks of each warp, rest = s_h x releases after the lower pick.
  std::vector<int> last_pick(static_cast<std::size_t>(f.warps), 0);
  std::vector<int> releases(static_cast<std::size_t>(f.warps), 0);
  for (int r = 1; r <= f.rows; ++r)
    for (int j = 1; j <= f.warps; ++j) {
      const auto k = static_cast<std::size_t>(j - 1);
      if (last_pick[k]) releases[k] += released(r, j);
      const int n = f.node(r, j);
      if (n < 0) continue;
      if (last_pick[k])
        f.segments.push_back({f.node(last_pick[k], j), n, releases[k] * f.stitch_height_mm, Thread::warp, j, r});
      last_pick[k] = r;
      releases[k] = 0;
    }

  // Cells: column c woven in row r and next in row r2.
  std::vector<int> last_row(static_cast<std::size_t>(f.warps), 0);
  auto weft_rest = [&](int r) {
    const auto i = static_cast<std::size_t>(r - 1);
    return f.row_length_mm[i] / (f.last_warp[i] - f.first_warp[i]);
  };
  auto warp_rest = [&](int r1, int r2, int j) {
    int n = 0;
    for (int r = r1 + 1; r <= r2; ++r) n += released(r, j);
    return n * f.stitch_height_mm;
  };
  for (int r = 1; r <= f.rows; ++r) {
    const auto i = static_cast<std::size_t>(r - 1);
    if (f.last_warp[i] - f.first_warp[i] < 1) continue;
    for (int c = f.first_warp[i]; c < f.last_warp[i]; ++c) {
      const auto k = static_cast<std::size_t>(c - 1);
      if (const int r0 = last_row[k]) {
        Cell cell;
        cell.v[0] = f.node(r0, c);
        cell.v[1] = f.node(r0, c + 1);
        cell.v[2] = f.node(r, c + 1);
        cell.v[3] = f.node(r, c);
        cell.row = r0;
        cell.column = c;
        cell.rest_width_mm = 0.5 * (weft_rest(r0) + weft_rest(r));
        cell.rest_height_mm = 0.5 * (warp_rest(r0, r, c) + warp_rest(r0, r, c + 1));
        f.cells.push_back(cell);
      }
      last_row[k] = r;
    }
  }
  return f;
}

std::vector<int> edge_nodes(const Fabric& f) {
  std::vector<char> edge(f.nodes.size(), 0);
  // A row's turn lies on the fabric's edge unless rows both below and above it reach beyond it (a
  // short row's turn, inside the fabric: the longer rows around it weave the column beyond).
  // below_first[i]: the least first warp of the rows before row i + 1 (f.warps + 1: none), and so on.
  const auto rows = static_cast<std::size_t>(f.rows);
  std::vector<int> below_first(rows + 1, f.warps + 1), below_last(rows + 1, 0), above_first(rows + 1, f.warps + 1),
      above_last(rows + 1, 0);
  for (std::size_t i = 0; i < rows; ++i) {
    const bool woven = f.first_warp[i] > 0;
    below_first[i + 1] = std::min(below_first[i], woven ? f.first_warp[i] : f.warps + 1);
    below_last[i + 1] = std::max(below_last[i], woven ? f.last_warp[i] : 0);
  }
  for (std::size_t i = rows; i-- > 0;) {
    const bool woven = f.first_warp[i] > 0;
    above_first[i] = std::min(above_first[i + 1], woven ? f.first_warp[i] : f.warps + 1);
    above_last[i] = std::max(above_last[i + 1], woven ? f.last_warp[i] : 0);
  }
  int first_row = 0, last_row = 0;
  for (int r = 1; r <= f.rows; ++r) {
    const auto i = static_cast<std::size_t>(r - 1);
    const int first = f.first_warp[i], last = f.last_warp[i];
    if (!first) continue;
    if (!first_row) first_row = r;
    last_row = r;
    if (below_first[i] >= first || above_first[i + 1] >= first) edge[static_cast<std::size_t>(f.node(r, first))] = 1;
    if (below_last[i] <= last || above_last[i + 1] <= last) edge[static_cast<std::size_t>(f.node(r, last))] = 1;
  }
  for (const int r : {first_row, last_row}) {
    if (!r) continue;
    const auto i = static_cast<std::size_t>(r - 1);
    for (int j = f.first_warp[i]; j <= f.last_warp[i]; ++j) edge[static_cast<std::size_t>(f.node(r, j))] = 1;
  }
  std::vector<int> out;
  for (std::size_t n = 0; n < edge.size(); ++n)
    if (edge[n]) out.push_back(static_cast<int>(n));
  return out;
}

wcode::Program flat_woven(const wcode::Program& program) {
  wcode::Program out = program;
  double sw = 0;
  if (const wcode::Directive* s = wcode::header_directive(out, "stitch")) sw = s->number("width_mm").value_or(0);
  int warps = 0;
  for (const auto& st : out.statements)
    if (const auto* in = std::get_if<wcode::Instruction>(&st); in && in->op == wcode::Op::release) {
      warps = static_cast<int>(in->bits.size());
      break;
    }
  // One C line a row, all 1: every warp pays out one s_h per row (a row's further C lines go).
  std::vector<wcode::Statement> kept;
  kept.reserve(out.statements.size());
  bool row_released = false;
  for (auto& st : out.statements) {
    const auto* in = std::get_if<wcode::Instruction>(&st);
    if (in && in->op == wcode::Op::release && row_released) continue;
    if (in) row_released = in->op == wcode::Op::release;
    kept.push_back(std::move(st));
  }
  out.statements = std::move(kept);
  for (auto& st : out.statements) {
    if (auto* in = std::get_if<wcode::Instruction>(&st); in && in->op == wcode::Op::release)
      std::fill(in->bits.begin(), in->bits.end(), std::uint8_t{1});
    if (auto* d = std::get_if<wcode::Directive>(&st); d && d->name == "row")
      for (auto& [k, v] : d->args) {
        if (k == "length_mm") v = fmt::format("{}", sw * (warps - 1));
        if (k == "first") v = "1";
        if (k == "last") v = std::to_string(warps);
      }
  }
  return out;
}

}  // namespace weave::predict
