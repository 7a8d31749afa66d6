// Parsing one .weave file into its syntax tree, with every syntax error located and reported.
#pragma once

#include <memory>

#include "weave/lang/ast.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::lang {

/// Limits the parser enforces so that hostile input cannot exhaust the stack or memory.
inline constexpr int kMaxNesting = 32;           ///< brackets and calls inside one another
inline constexpr double kMaxMagnitude = 1e9;     ///< largest |number| accepted anywhere
inline constexpr long long kMaxIndex = 1000000;  ///< largest warp or row number in a selector
inline constexpr int kLongFloatDigits = 6;       ///< more decimals than this draws a warning

/// Parses `src`. Every syntax error is added to `diags` (parsing resumes at the next
/// statement or declaration); warnings (long numbers) too. Declarations that failed
/// to parse are left out of the result. Never throws for bad input.
ast::File parse(const diag::SourcePtr& src, diag::Diagnostics& diags);

/// The same, shared: with `reuse`, a file whose path and text equal one parsed before in this
/// process without any diagnostic gets that tree again instead of a new parse (the standard
/// library's modules, read by every recipe: the fuzzer, a watch or a language server parse
/// them once). Thread-safe; the cache holds at most 64 files.
std::shared_ptr<const ast::File> parse_shared(const diag::SourcePtr& src, diag::Diagnostics& diags, bool reuse);

}  // namespace weave::lang
