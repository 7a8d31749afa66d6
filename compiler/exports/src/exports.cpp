// Reading a compile report into a page, and the three exports of a job together.
#include "weave/exports/exports.hpp"

#include <fmt/core.h>
#include <tbb/parallel_invoke.h>

#include "weave/exports/jacquard.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::exports {
namespace {

[[noreturn]] void bad_report(const std::string& path, const std::string& what) {
  throw diag::UserError(fmt::format("{}: error: not a compile report of this W-code: {}", path, what));
}

std::optional<double> number_at(const nlohmann::ordered_json& j, const char* key) {
  if (auto it = j.find(key); it != j.end() && it->is_number()) return it->get<double>();
  return std::nullopt;
}

}  // namespace

void add_report(PageInput& in, const nlohmann::ordered_json& report, const std::string& path) {
  if (!report.is_object()) bad_report(path, "it is not a JSON object");
  if (auto it = report.find("materials"); it != report.end() && it->is_object())
    for (const auto& [name, m] : it->items()) {
      if (!m.is_object()) continue;
      Material mat = material_of(in.materials, name);
      if (auto c = m.find("color"); c != m.end() && c->is_string())
        if (auto rgb = parse_hex_colour(c->get<std::string>())) mat.colour = *rgb;
      if (auto s = m.find("stiff"); s != m.end() && s->is_boolean()) mat.stiff = s->get<bool>();
      if (auto d = number_at(m, "diameter_mm")) mat.diameter_mm = *d;
      if (auto d = m.find("description"); d != m.end() && d->is_string()) mat.description = d->get<std::string>();
      in.materials[name] = mat;
    }
  if (auto it = report.find("warps"); it != report.end()) {
    if (!it->is_array()) bad_report(path, "`warps` is not a list");
    if (static_cast<int>(it->size()) != in.draft.warps)
      bad_report(path, fmt::format("it lists {} warps, the W-code has {}", it->size(), in.draft.warps));
    in.lengths.clear();
    int j = 0;
    for (const auto& w : *it) {
      ++j;
      if (!w.is_object()) bad_report(path, fmt::format("warp {} is not an object", j));
      WarpLength l{j, number_at(w, "length_mm"), number_at(w, "mapped_length_mm").value_or(in.draft.releases(j) *
                                                                                         in.draft.stitch_height_mm.value_or(1.0))};
      in.lengths.push_back(l);
    }
  }
  if (auto m = number_at(report, "estimated_weaving_min")) {
    in.minutes = *m;
    in.minutes_source = "the compiler's estimate from the machine's timings";
  }
  // `source = auto`: the screened planes and the chosen source (report `source`).
  auto vec3 = [](const nlohmann::ordered_json& j) -> std::optional<std::array<double, 3>> {
    if (!j.is_array() || j.size() != 3) return std::nullopt;
    std::array<double, 3> v{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!j[i].is_number()) return std::nullopt;
      v[i] = j[i].get<double>();
    }
    return v;
  };
  if (auto src = report.find("source"); src != report.end() && src->is_object())
    if (auto planes = src->find("screened_planes"); planes != src->end()) {
      if (!planes->is_array()) bad_report(path, "`source.screened_planes` is not a list");
      in.source_planes.clear();
      for (const auto& p : *planes) {
        const auto n = p.is_object() && p.contains("normal") ? vec3(p.at("normal")) : std::nullopt;
        if (!n) bad_report(path, fmt::format("screened plane {} has no normal of three numbers", in.source_planes.size() + 1));
        in.source_planes.push_back({*n, number_at(p, "total").value_or(0), !p.contains("fits") || p.at("fits") != false});
      }
      if (auto k = src->find("kind"); k != src->end() && *k == "plane" && src->contains("normal"))
        in.chosen_normal = vec3(src->at("normal"));
      if (auto r = src->find("recipe"); r != src->end() && r->is_string()) in.chosen_source = r->get<std::string>();
    }
  // The darts cut into the surface (report `darts.cuts`), drawn on the 3D view.
  if (auto darts = report.find("darts"); darts != report.end() && darts->is_object())
    if (auto cuts = darts->find("cuts"); cuts != darts->end()) {
      if (!cuts->is_array()) bad_report(path, "`darts.cuts` is not a list");
      in.darts.clear();
      for (const auto& c : *cuts) {
        const auto from = c.is_object() && c.contains("from") ? vec3(c.at("from")) : std::nullopt;
        const auto to = c.is_object() && c.contains("to") ? vec3(c.at("to")) : std::nullopt;
        if (!from || !to) bad_report(path, fmt::format("dart {} has no `from` and `to` of three numbers", in.darts.size() + 1));
        in.darts.push_back({*from, *to, c.value("automatic", false)});
      }
    }
}

Files make_files(const PageInput& in) {
  // Three independent files: the page (the longest) on one core, the WIF and the image on the other.
  Files f;
  tbb::parallel_invoke([&] { f.html = write_page(in); },
                       [&] {
                         f.wif = write_wif(in.draft, in.materials);
                         f.jacquard_png = jacquard_png(in.draft);
                       });
  return f;
}

Paths paths_beside(const std::string& base) { return {base + ".wif", base + ".jacquard.png", base + ".html"}; }

}  // namespace weave::exports
