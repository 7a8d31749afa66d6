// The W-code IR: what the compiler emits, the reader parses, and the runtime executes.
#pragma once

#include <cstdint>
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "weave/wcode/isa.hpp"

namespace weave::wcode {

/// One A-E command. `bits` holds one 0/1 per warp (warp 1 first) for B and C;
/// `direction` is 0 (left to right) or 1 (right to left) for D. `line` is the
/// 1-based source line when read from text (0 when generated).
struct Instruction {
  Op op = Op::init;
  std::vector<std::uint8_t> bits;
  int direction = 0;
  int line = 0;
};

/// An extended annotation `@name key=value ...` (values may be "quoted").
struct Directive {
  std::string name;
  std::vector<std::pair<std::string, std::string>> args;
  int line = 0;

  /// The value of `key`, or `fallback` when absent.
  const std::string& get(const std::string& key, const std::string& fallback) const {
    for (const auto& [k, v] : args)
      if (k == key) return v;
    return fallback;
  }
  /// Typed accessors (the reader has checked every value against its ValueKind in isa.hpp):
  /// the text of `key`, or nullopt when absent.
  std::optional<std::string> text(const std::string& key) const {
    for (const auto& [k, v] : args)
      if (k == key) return v;
    return std::nullopt;
  }
  /// The value of `key` as a finite number, or nullopt when absent or not one.
  std::optional<double> number(const std::string& key) const {
    for (const auto& [k, v] : args)
      if (k == key) {
        double x = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        if (ec != std::errc() || end != v.data() + v.size() || !std::isfinite(x)) return std::nullopt;
        return x;
      }
    return std::nullopt;
  }
};

/// A free comment line `; text` (kept so that a round trip is lossless).
struct Comment {
  std::string text;
  int line = 0;
};

using Statement = std::variant<Instruction, Directive, Comment>;

/// A whole job in program order. A valid program is: A, then rows of B, one or more C, D
/// (with directives and comments anywhere), then E.
struct Program {
  std::vector<Statement> statements;
};

/// One woven row of a valid program, as the runtime executes it: the directives met
/// since the previous row's D (e.g. @row, @inlay, @pause), then B, its C lines, D.
/// Pointers are into the Program, which must outlive the view.
struct RowView {
  int index = 0;  ///< 1-based weaving row
  std::vector<const Directive*> directives;
  const Instruction* lift = nullptr;          ///< B
  std::vector<const Instruction*> releases;   ///< the row's C lines in order (at least one); each releases one s_h
  const Instruction* shuttle = nullptr;       ///< D

  /// Stitch heights warp `j` (1-based) pays out in this row: the C lines whose bit j is 1.
  int released(int j) const;
  /// Per warp (warp 1 at [0]), released(j): the row's C lines summed.
  std::vector<int> release_counts() const;
};

/// The rows of `p` in order. Precondition: `p` passes check_wcode/check_program
/// (InternalError otherwise). O(statements).
std::vector<RowView> rows_of(const Program& p);

/// The first directive named `name` before A (job-level metadata such as @machine), or nullptr.
const Directive* header_directive(const Program& p, std::string_view name);

/// One instruction in words, from the ISA table: "B lift: warps 2, 4 of 5 up".
std::string describe(const Instruction& in);

}  // namespace weave::wcode
