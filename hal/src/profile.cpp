// Loading a machine profile from JSON; every key optional, every value checked.
#include "weave/hal/profile.hpp"

#include <fstream>
#include <initializer_list>
#include <utility>
#include <sstream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "weave/diag/diagnostics.hpp"
#include "weave/diag/file_text.hpp"

namespace weave::hal {

Profile Profile::load(const std::string& path) {
  const std::string text = diag::read_input_file(path, "machine profile");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw diag::UserError(fmt::format("{}: machine profile: {}", path, diag::json_syntax_problem(text, e.byte)));
  }
  if (!j.is_object()) throw diag::UserError(fmt::format("{}: machine profile must be a JSON object", path));
  Profile p;
  auto number = [&](const nlohmann::json& v, const std::string& key) {
    if (!v.is_number() || !(v.get<double>() > 0))
      throw diag::UserError(fmt::format("{}: profile key `{}` must be a positive number", path, key));
    return v.get<double>();
  };
  for (const auto& [key, v] : j.items()) {
    if (key == "name") {
      if (!v.is_string()) throw diag::UserError(fmt::format("{}: profile key `name` must be a string", path));
      p.name = v.get<std::string>();
    } else if (key == "warps") {
      if (!v.is_number_integer() || v.get<int>() <= 0 || v.get<int>() > 10000)
        throw diag::UserError(fmt::format("{}: profile key `warps` must be an integer 1..10000", path));
      p.warps = v.get<int>();
    } else if (key == "stitch_width_mm") {
      p.stitch_width_mm = number(v, key);
    } else if (key == "stitch_height_mm") {
      p.stitch_height_mm = number(v, key);
    } else if (key == "timings_s") {
      if (!v.is_object()) throw diag::UserError(fmt::format("{}: profile key `timings_s` must be an object", path));
      Timings& t = p.timings;
      const std::pair<const char*, double*> fields[] = {
          {"reset", &t.reset_s},           {"home", &t.home_s},
          {"park", &t.park_s},             {"platform", &t.platform_s},
          {"solenoids", &t.solenoids_s},   {"beam_per_mm", &t.beam_s_per_mm},
          {"reed_to_middle", &t.reed_to_middle_s}, {"reed_under_clamp", &t.reed_under_clamp_s},
          {"reed_back", &t.reed_back_s},   {"blade", &t.blade_s},
          {"limiters", &t.limiters_s},     {"clamp", &t.clamp_s},
          {"shuttle_travel", &t.shuttle_travel_s}, {"inlay", &t.inlay_s}};
      for (const auto& [tk, tv] : v.items()) {
        double* slot = nullptr;
        for (const auto& [fname, fptr] : fields)
          if (tk == fname) slot = fptr;
        if (!slot) {
          std::string known;
          for (const auto& f : fields) known += std::string(known.empty() ? "" : ", ") + f.first;
          throw diag::UserError(fmt::format("{}: unknown timing `{}` (known: {})", path, tk, known));
        }
        *slot = number(tv, "timings_s." + tk);
      }
    } else {
      throw diag::UserError(fmt::format(
          "{}: unknown profile key `{}` (known: name, warps, stitch_width_mm, stitch_height_mm, timings_s)", path, key));
    }
  }
  return p;
}

namespace {

double beat_s(const Timings& t) {
  return t.reed_to_middle_s + 2 * t.limiters_s + 2 * t.blade_s + 2 * t.clamp_s + t.reed_under_clamp_s + t.reed_back_s;
}

// Scales the motion times of one phase (each slot counted `times` per phase) so that the
// phase takes `want_s`; a phase that took no time is split evenly over its motions.
void scale(std::initializer_list<std::pair<double*, int>> slots, double want_s) {
  double have_s = 0;
  int motions = 0;
  for (const auto& [slot, times] : slots) {
    have_s += *slot * times;
    motions += times;
  }
  for (const auto& [slot, times] : slots) *slot = have_s > 0 ? *slot * want_s / have_s : want_s / motions;
}

}  // namespace

PhaseTimings Profile::phases() const {
  const Timings& t = timings;
  return PhaseTimings{(t.reset_s + t.home_s) * 1000,
                      (2 * t.platform_s + t.solenoids_s) * 1000,
                      t.beam_s_per_mm * 1000,
                      t.shuttle_travel_s * 1000,
                      beat_s(timings) * 1000,
                      t.park_s * 1000,
                      t.inlay_s * 1000};
}

void Profile::set_phases(const PhaseTimings& p) {
  Timings& t = timings;
  scale({{&t.reset_s, 1}, {&t.home_s, 1}}, p.init_ms / 1000);
  scale({{&t.platform_s, 2}, {&t.solenoids_s, 1}}, p.lift_ms / 1000);
  t.beam_s_per_mm = p.release_ms_per_mm / 1000;
  t.shuttle_travel_s = p.shuttle_ms / 1000;
  scale({{&t.reed_to_middle_s, 1}, {&t.limiters_s, 2}, {&t.blade_s, 2}, {&t.clamp_s, 2}, {&t.reed_under_clamp_s, 1},
         {&t.reed_back_s, 1}},
        p.beat_ms / 1000);
  t.park_s = p.end_ms / 1000;
  t.inlay_s = p.inlay_ms / 1000;
}

double Profile::estimate_s(const std::vector<Row>& rows, int inlays, double height_mm) const {
  const Timings& t = timings;
  double s = t.reset_s + t.home_s + inlays * t.inlay_s + t.park_s;
  for (const Row& r : rows)
    s += 2 * t.platform_s + (r.new_lift ? t.solenoids_s : 0) + (r.releases ? t.beam_s_per_mm * height_mm : 0) +
         t.shuttle_travel_s + beat_s(t);
  return s;
}

}  // namespace weave::hal
