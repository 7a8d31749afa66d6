// Views over the W-code IR for its consumers (runtime, REPL): rows, header metadata, descriptions.
#include "weave/wcode/program.hpp"

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::wcode {

std::vector<RowView> rows_of(const Program& p) {
  std::vector<RowView> rows;
  RowView cur;
  bool started = false;
  for (const auto& s : p.statements) {
    if (const auto* d = std::get_if<Directive>(&s)) {
      if (started) cur.directives.push_back(d);
      continue;
    }
    const auto* in = std::get_if<Instruction>(&s);
    if (!in) continue;
    switch (in->op) {
      case Op::init:
        WEAVE_ASSERT(!started, "rows_of needs a valid program: one A");
        started = true;
        break;
      case Op::lift:
        WEAVE_ASSERT(started && !cur.lift, "rows_of needs a valid program: B starts a row");
        cur.lift = in;
        break;
      case Op::release:
        WEAVE_ASSERT(cur.lift && cur.releases.size() < static_cast<std::size_t>(kMaxReleasesPerRow),
                     "rows_of needs a valid program: C follows B or C, at most kMaxReleasesPerRow a row");
        cur.releases.push_back(in);
        break;
      case Op::shuttle:
        WEAVE_ASSERT(!cur.releases.empty() && !cur.shuttle, "rows_of needs a valid program: D follows C");
        cur.shuttle = in;
        cur.index = static_cast<int>(rows.size()) + 1;
        rows.push_back(std::move(cur));
        cur = RowView{};
        break;
      case Op::end:
        WEAVE_ASSERT(started && !cur.lift, "rows_of needs a valid program: E after a complete row");
        return rows;
    }
  }
  WEAVE_ASSERT(false, "rows_of needs a valid program: it ends with E");
  return rows;
}

int RowView::released(int j) const {
  int n = 0;
  for (const Instruction* c : releases) n += c->bits[static_cast<std::size_t>(j - 1)];
  return n;
}

std::vector<int> RowView::release_counts() const {
  std::vector<int> out(releases.empty() ? 0 : releases.front()->bits.size(), 0);
  for (const Instruction* c : releases)
    for (std::size_t j = 0; j < out.size(); ++j) out[j] += c->bits[j];
  return out;
}

const Directive* header_directive(const Program& p, std::string_view name) {
  for (const auto& s : p.statements) {
    if (const auto* in = std::get_if<Instruction>(&s); in) return nullptr;
    if (const auto* d = std::get_if<Directive>(&s); d && d->name == name) return d;
  }
  return nullptr;
}

std::string describe(const Instruction& in) {
  const OpSpec& s = spec(in.op);
  std::string out = fmt::format("{} {}", s.letter, s.name);
  switch (s.payload) {
    case Payload::none: break;
    case Payload::warp_bits: {
      std::string set;
      std::size_t count = 0;
      for (std::size_t j = 0; j < in.bits.size(); ++j)
        if (in.bits[j]) {
          if (++count <= 12) set += fmt::format("{}{}", count > 1 ? ", " : "", j + 1);
        }
      if (count > 12) set += fmt::format(", ... ({} in all)", count);
      const char* what = in.op == Op::lift ? "up" : "released";
      out += count == 0 ? fmt::format(": no warp {} (of {})", what, in.bits.size())
                        : fmt::format(": warp{} {} of {} {}", count == 1 ? "" : "s", set, in.bits.size(), what);
      break;
    }
    case Payload::direction: out += in.direction == 0 ? ": left to right" : ": right to left"; break;
  }
  return out;
}

}  // namespace weave::wcode
