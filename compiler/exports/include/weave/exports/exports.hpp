// The three exports of a job together: what `weave compile` writes beside the W-code and `weave export` writes for any W-code.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "weave/exports/page.hpp"
#include "weave/exports/wif.hpp"

namespace weave::exports {

/// What a compile report (<piece>.report.json, see docs/language.md) adds to a page: the
/// materials (colour, stiffness, diameter), each warp's surface and woven length
/// (length_mm, mapped_length_mm), the time estimate (estimated_weaving_min) and the darts (darts.cuts). Keys it
/// does not have are left as they were. Throws diag::UserError("PATH: error: ...") when
/// it is not a report of this job: not an object, or a warp list of another size.
void add_report(PageInput& in, const nlohmann::ordered_json& report, const std::string& path);

/// The bytes of the three files.
struct Files {
  std::string wif;           ///< write_wif
  std::string jacquard_png;  ///< jacquard_png
  std::string html;          ///< write_page
};
Files make_files(const PageInput& in);

/// The three paths beside `base` (a path without extension): base.wif, base.jacquard.png, base.html.
struct Paths {
  std::string wif, jacquard_png, html;
};
Paths paths_beside(const std::string& base);

}  // namespace weave::exports
