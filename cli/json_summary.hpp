// `--json` summaries of `weave check` and `weave compile`: one JSON document on stdout (schema in docs/wcode.md, docs/language.md).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "weave/diag/diagnostics.hpp"

namespace weave::cli {

/// Every diagnostic as {"severity", "file", "line", "column", "message"} (line/column 0 = none).
nlohmann::ordered_json diagnostics_json(const diag::Diagnostics& diags);

/// Prints `j` on stdout as one document: numbers tidied (diag::tidy_numbers), invalid UTF-8
/// replaced (never a serialisation error), a final newline.
void print_json(nlohmann::ordered_json j);

}  // namespace weave::cli
