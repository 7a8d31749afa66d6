// Test helper: per-warp woven stitches recounted from W-code text alone (no compiler code involved).
#pragma once

#include <istream>
#include <regex>
#include <string>
#include <vector>

namespace weave::test {

/// Per warp: the C bits set in weaving rows 2.. (row 1 is the set-up shed, Step 4's copy).
inline std::vector<int> recount_c_bits(std::istream& wcode) {
  std::vector<int> count;
  std::string line;
  int row = 0;
  while (std::getline(wcode, line)) {
    if (line.empty() || line[0] != 'C') continue;
    if (count.empty()) count.assign(line.size() - 1, 0);
    if (++row == 1) continue;
    for (std::size_t j = 1; j < line.size() && j <= count.size(); ++j) count[j - 1] += line[j] == '1';
  }
  return count;
}

/// Per warp, the C bits of weaving rows 2.. split by the row's `@row first= last=` (the warps
/// where its weft turns): `woven` inside them, `floats` outside (a release the row does not weave).
/// A row without the keys counts wholly as woven.
struct SplitReleases {
  std::vector<int> woven, floats;
};

inline SplitReleases recount_c_bits_split(std::istream& wcode) {
  SplitReleases out;
  std::string line;
  const std::regex first_re(R"( first=(\d+))"), last_re(R"( last=(\d+))");
  int row = 0, first = 0, last = 0;
  while (std::getline(wcode, line)) {
    if (line.rfind("@row", 0) == 0) {
      std::smatch m;
      first = std::regex_search(line, m, first_re) ? std::stoi(m[1]) : 0;
      last = std::regex_search(line, m, last_re) ? std::stoi(m[1]) : 0;
      continue;
    }
    if (line.empty() || line[0] != 'C') continue;
    if (out.woven.empty()) out.woven.assign(line.size() - 1, 0), out.floats.assign(line.size() - 1, 0);
    if (++row == 1) continue;
    for (std::size_t j = 1; j < line.size() && j <= out.woven.size(); ++j) {
      if (line[j] != '1') continue;
      const bool inside = first == 0 || (static_cast<int>(j) >= first && static_cast<int>(j) <= last);
      ++(inside ? out.woven : out.floats)[j - 1];
    }
  }
  return out;
}

}  // namespace weave::test
