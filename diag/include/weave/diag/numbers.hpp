// Numbers in messages and JSON: one formatter (integers as integers, fixed-point lengths, singular/plural, ranges).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace weave::diag {

/// `x` for a human: an integral value as an integer ("100", never "1e+02" or 300 digits),
/// else fixed-point with at most `decimals` decimals, trailing zeros dropped ("2.5", "7.28",
/// "2391990"), a value that would round to 0 with 3 significant digits ("0.002"); "inf",
/// "-inf" and "nan" as such. Magnitudes of 1e15 and more use 6 significant
/// digits with an exponent ("1e+308").
std::string number(double x, int decimals = 3);

/// A length: number(x, 2) + " mm" ("2 mm", "144.56 mm", "2391990 mm").
std::string mm(double x);

/// "1 row", "3 rows", "0 rows": `n` and `noun`, plural ("s" added, or `plural` when given) unless n == 1.
std::string count(long long n, std::string_view noun, std::string_view plural = {});

/// A closed range of values: "2 mm" when lo == hi as printed, else "0.5..4 mm"
/// (`unit` may be empty: "1..100").
std::string range(double lo, double hi, std::string_view unit = {}, int decimals = 3);

/// A JSON number without float noise: an integral value (|x| < 2^53) as an integer, any other
/// finite value as the shortest double that prints with 12 significant digits
/// (10.399999999999999 -> 10.4), a non-finite one unchanged.
double tidy(double x);

/// tidy() applied to every number of a nlohmann JSON tree (report.json, run.json, --json):
/// counts become integers ("columns": 70, not 70.0). Header-only so that diag needs no JSON library.
template <class Json>
void tidy_numbers(Json& j) {
  if (j.is_object() || j.is_array()) {
    for (auto& v : j) tidy_numbers(v);
  } else if (j.is_number_float()) {
    const double x = j.template get<double>();
    const double t = tidy(x);
    if (std::isfinite(t) && std::fabs(t) < 9007199254740992.0 && t == std::floor(t))
      j = static_cast<std::int64_t>(t);
    else
      j = t;
  }
}

}  // namespace weave::diag
