// The --json documents of check and compile.
#include "json_summary.hpp"

#include <cstdio>

#include "weave/diag/numbers.hpp"

namespace weave::cli {

nlohmann::ordered_json diagnostics_json(const diag::Diagnostics& diags) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const diag::Diagnostic& d : diags.items()) {
    const char* sev = d.severity == diag::Severity::error ? "error" : d.severity == diag::Severity::warning ? "warning" : "note";
    out.push_back({{"severity", sev},
                   {"file", d.where.file},
                   {"line", d.where.line},
                   {"column", d.where.column},
                   {"message", d.message}});
  }
  return out;
}

void print_json(nlohmann::ordered_json j) {
  diag::tidy_numbers(j);
  const std::string text = j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  std::fwrite(text.data(), 1, text.size(), stdout);
}

}  // namespace weave::cli
