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
#include "weave/diag/numbers.hpp"

namespace weave::hal {

std::span<const ProfileKey> Profile::keys() {
  static const ProfileKey table[] = {
      {"warps", "", 1, 10000},
      {"stitch_width_mm", "mm", 0.1, 50},
      {"stitch_height_mm", "mm", 0.1, 50},
      {"stitch_height_min_mm", "mm", 0.1, 50},
      {"stitch_height_max_mm", "mm", 0.1, 50},
      {"timings_s.reset", "s", 0.001, 3600},
      {"timings_s.home", "s", 0.001, 3600},
      {"timings_s.park", "s", 0.001, 3600},
      {"timings_s.platform", "s", 0.001, 3600},
      {"timings_s.solenoids", "s", 0.001, 3600},
      {"timings_s.beam_per_mm", "s per mm", 0.001, 3600},
      {"timings_s.reed_to_middle", "s", 0.001, 3600},
      {"timings_s.reed_under_clamp", "s", 0.001, 3600},
      {"timings_s.reed_back", "s", 0.001, 3600},
      {"timings_s.blade", "s", 0.001, 3600},
      {"timings_s.limiters", "s", 0.001, 3600},
      {"timings_s.clamp", "s", 0.001, 3600},
      {"timings_s.shuttle_travel", "s", 0.001, 3600},
      {"timings_s.inlay", "s", 0.001, 86400},
  };
  return table;
}

Profile Profile::load(const std::string& path) {
  const std::string text = diag::read_input(path, diag::InputKind::profile);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw diag::UserError(fmt::format("{}: machine profile: {}", path, diag::json_syntax_problem(text, e.byte)));
  } catch (const nlohmann::json::out_of_range&) {  // a number beyond double (found by fuzz.profile)
    throw diag::UserError(fmt::format("{}: machine profile: it holds a number too large to read; every value has a range (docs/runtime.md)", path));
  }
  if (!j.is_object()) throw diag::UserError(fmt::format("{}: machine profile must be a JSON object", path));
  Profile p;
  // Every number has a physical range (Profile::keys(), docs/runtime.md): a value outside it
  // is refused naming the key and the range, so no estimate can overflow to inf.
  auto number = [&](const nlohmann::json& v, const std::string& key) {
    const ProfileKey* k = nullptr;
    for (const ProfileKey& c : keys())
      if (c.key == key) k = &c;
    if (!k) throw diag::InternalError("profile key `" + key + "` has no range in Profile::keys()");
    const bool integer = k->unit.empty();
    const bool is_num = integer ? v.is_number_integer() : v.is_number();
    const double x = is_num ? v.get<double>() : 0;
    if (!is_num || !(x >= k->min && x <= k->max))
      throw diag::UserError(fmt::format("{}: profile key `{}` must be {} in {}{}", path, key,
                                        integer ? "an integer" : "a number", diag::range(k->min, k->max, k->unit),
                                        is_num ? fmt::format(", not {}", diag::number(x, 6)) : ""));
    return x;
  };
  for (const auto& [key, v] : j.items()) {
    if (key == "name") {
      if (!v.is_string()) throw diag::UserError(fmt::format("{}: profile key `name` must be a string", path));
      p.name = v.get<std::string>();
    } else if (key == "warps") {
      p.warps = static_cast<int>(number(v, key));
    } else if (key == "stitch_width_mm") {
      p.stitch_width_mm = number(v, key);
    } else if (key == "stitch_height_mm") {
      p.stitch_height_mm = number(v, key);
    } else if (key == "stitch_height_min_mm") {
      p.stitch_height_min_mm = number(v, key);
    } else if (key == "stitch_height_max_mm") {
      p.stitch_height_max_mm = number(v, key);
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
      throw diag::UserError(fmt::format("{}: unknown profile key `{}` (known: name, warps, stitch_width_mm, "
                                        "stitch_height_mm, stitch_height_min_mm, stitch_height_max_mm, timings_s)",
                                        path, key));
    }
  }
  if (p.stitch_height_min_mm > p.stitch_height_max_mm)
    throw diag::UserError(fmt::format("{}: stitch_height_min_mm {} is more than stitch_height_max_mm {}", path,
                                      diag::mm(p.stitch_height_min_mm), diag::mm(p.stitch_height_max_mm)));
  if (p.stitch_height_mm < p.stitch_height_min_mm || p.stitch_height_mm > p.stitch_height_max_mm)
    throw diag::UserError(fmt::format("{}: stitch_height_mm {} is outside the machine's stitch height range {}", path,
                                      diag::mm(p.stitch_height_mm),
                                      diag::range(p.stitch_height_min_mm, p.stitch_height_max_mm, "mm")));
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
    s += 2 * t.platform_s + (r.new_lift ? t.solenoids_s : 0) + r.releases * t.beam_s_per_mm * height_mm +
         t.shuttle_travel_s + beat_s(t);
  return s;
}

}  // namespace weave::hal
