// A unified diff of two texts (what `weave fmt --diff` prints).
#pragma once

#include <string>

namespace weave::cli {

/// The changes from `before` to `after` as a unified diff (`--- old_name`, `+++ new_name`,
/// `@@` hunks with three lines of context); "" when the texts are equal. The common start
/// and end are matched first; the middle by a longest common subsequence when it is at most
/// 4 million line pairs, else it is shown as replaced as a whole (still a correct diff).
std::string unified_diff(const std::string& before, const std::string& after, const std::string& old_name,
                         const std::string& new_name);

}  // namespace weave::cli
