// The W-code writer: Program -> extended text (A-E lines, @directives, ; comments) or strict text (A-E only).
#pragma once

#include <string>
#include <string_view>

#include "weave/wcode/program.hpp"

namespace weave::wcode {

/// One statement as its line(s), without the final '\n'. A comment whose text holds
/// newlines becomes several `;` lines.
std::string format_statement(const Statement& s);

/// A directive value as written: bare when it is non-empty and has no blank, quote,
/// backslash, '=', ';' or control byte; otherwise "quoted" with \\ \" \n \t escapes.
std::string quote_value(std::string_view value);

/// Every statement, one per line, each ending in '\n' (extended form).
std::string write_wcode(const Program& p);

/// Only the A-E instructions (strict form). Equals the lines of write_wcode(p) that
/// start with A-E, byte for byte.
std::string write_strict(const Program& p);

}  // namespace weave::wcode
