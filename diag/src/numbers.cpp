// The one number formatter of messages and the JSON number tidier.
#include "weave/diag/numbers.hpp"

#include <cstdlib>

#include <fmt/core.h>

namespace weave::diag {

std::string number(double x, int decimals) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (std::fabs(x) >= 1e15) return fmt::format("{:.6g}", x);
  if (decimals < 0) decimals = 0;
  // A small value that would round to 0 keeps 3 significant digits (0.002 mm, not 0 mm).
  if (x != 0 && std::fabs(x) < 0.5 * std::pow(10.0, -decimals))
    decimals = 2 - static_cast<int>(std::floor(std::log10(std::fabs(x))));
  std::string s = fmt::format("{:.{}f}", x, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string mm(double x) { return number(x, 2) + " mm"; }

std::string count(long long n, std::string_view noun, std::string_view plural) {
  if (n == 1) return fmt::format("1 {}", noun);
  if (!plural.empty()) return fmt::format("{} {}", n, plural);
  return fmt::format("{} {}s", n, noun);
}

std::string range(double lo, double hi, std::string_view unit, int decimals) {
  const std::string a = number(lo, decimals);
  const std::string b = number(hi, decimals);
  const std::string values = a == b ? a : fmt::format("{}..{}", a, b);
  return unit.empty() ? values : fmt::format("{} {}", values, unit);
}

double tidy(double x) {
  if (!std::isfinite(x) || x == 0) return x;
  const std::string s = fmt::format("{:.12g}", x);
  return std::strtod(s.c_str(), nullptr);
}

}  // namespace weave::diag
