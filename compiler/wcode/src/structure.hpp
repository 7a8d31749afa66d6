// The W-code's structural rules (cross-line): checked on what the line reader produced, or on a built Program.
#pragma once

#include <algorithm>
#include <charconv>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include "bounded.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/program.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace weave::wcode::detail {

/// Parses a whole number (digits only) into `out`; false on junk or overflow.
inline bool parse_int(std::string_view v, long long& out) {
  if (v.empty() || !std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; })) return false;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  return ec == std::errc() && p == v.data() + v.size();
}

/// What the structural pass needs from a reading: the statements, the lines whose A-E
/// payload was malformed (their rows keep their place but are not judged again),
/// every `@machine warps=N` as (line, N), and the lines that could not be read as any
/// statement (an unknown command: whatever it was meant to be, the row structure around it
/// is not judged, so that one slip gives one error).
struct ReadLines {
  const Program& program;
  const std::set<int>& malformed;
  const std::vector<std::pair<int, int>>& machine_lines;
  const std::set<int>& unreadable;
};

/// The cross-line rules: A first, rows of B C D, E last, one width, alternating D, no lift
/// while held, the machine's width (options). Diagnostics go to `diags`, located in `src`.
WcodeSummary check_structure(const diag::SourceFile& src, BoundedDiagnostics& diags, const ReadLines& read,
                             const CheckOptions& options);

}  // namespace weave::wcode::detail
