// Serialising the compile report: the one place its JSON shape is written.
#include "weave/pipeline/report.hpp"

#include "weave/geom/choose_source.hpp"

namespace weave::pipeline {
namespace {

using json = nlohmann::ordered_json;

json material_json(const lang::Material& m) {
  json j{{"description", m.description}, {"diameter_mm", m.diameter_mm}, {"color", m.color}, {"stiff", m.stiff},
         {"tolerates_uturn", m.tolerates_uturn}};
  if (m.resistance_ohm_per_m) j["resistance_ohm_per_m"] = *m.resistance_ohm_per_m;
  if (!m.base.empty()) j["base"] = m.base;
  return j;
}

json point_json(const geom::Point3& p) { return json::array({p[0], p[1], p[2]}); }
json vec_json(const Eigen::Vector3d& p) { return json::array({p.x(), p.y(), p.z()}); }

json score_json(const geom::SourceScore& s) {
  json j{{"total", s.total}, {"fits", s.fits}, {"exact", s.exact}, {"warps", s.warps}, {"rows", s.rows},
         {"darts", s.darts}, {"stitch_distortion", s.distortion}, {"split_warps", s.splits},
         {"short_rows", s.short_rows}, {"worst_warp_error_stitches", s.fidelity}, {"asymmetry", s.asymmetry}};
  if (s.rough) j["rough"] = true;  // screened only on the rough copy of the screening mesh
  if (!s.fits) j["why_not"] = s.why_not;
  return j;
}

json spec_json(const geom::SourceSpec& s) {
  static const char* kinds[] = {"plane", "polyline", "boundary", "point", "auto"};
  json j{{"kind", kinds[static_cast<int>(s.kind)]}, {"recipe", geom::recipe_text(s)}};
  if (s.kind == geom::SourceKind::plane) {
    j["normal"] = point_json(s.normal);
    j["point"] = point_json(s.point);
  } else {
    j["points"] = json::array();
    for (const auto& p : s.points) j["points"].push_back(point_json(p));
  }
  return j;
}

/// `source`: the source used, and with `source = auto` how it was chosen.
json source_json(const geom::SourceSpec& source, const std::optional<compiler::SourceChoice>& choice) {
  json j = spec_json(source);
  j["chosen"] = choice.has_value();
  if (!choice) return j;
  j["score"] = score_json(choice->chosen.score);
  j["family"] = choice->chosen.family;
  j["screened"] = choice->candidates;
  j["screening_faces"] = choice->coarse_faces;
  j["rough_faces"] = choice->rough_faces;
  j["screened_on_screening_faces"] = choice->fine;
  j["finished"] = choice->finished;
  j["stopped"] = choice->stopped;
  if (choice->mirror)
    j["mirror"] = {{"normal", vec_json(choice->mirror->normal)}, {"point", vec_json(choice->mirror->point)},
                   {"rms_mm", choice->mirror->rms_mm}};
  // Every screened plane with its screening score: the page draws them over the sphere of directions.
  json planes = json::array();
  for (const auto& c : choice->screened)
    if (c.spec.kind == geom::SourceKind::plane)
      planes.push_back({{"normal", point_json(c.spec.normal)}, {"total", c.score.total}, {"fits", c.score.fits}});
  j["screened_planes"] = planes;
  return j;
}

}  // namespace

nlohmann::ordered_json to_json(const PieceReport& r) {
  json warps = json::array();
  for (const auto& w : r.warps)
    warps.push_back({{"index", w.warp.index},
                     {"distance_mm", w.warp.distance_mm},
                     {"length_mm", w.warp.length_mm},
                     {"float_mm", w.warp.float_mm},
                     {"float_stitches", w.warp.float_stitches},
                     {"mapped_length_mm", w.warp.mapped_length_mm},
                     {"material", w.material},
                     {"stitches", w.warp.stitches},
                     {"released", w.released},
                     {"released_mm", w.released_mm}});
  json inlays = json::array();
  for (const auto& in : r.inlays) inlays.push_back({{"material", in.material}, {"after_row", in.after_row}});
  json materials = json::object();
  for (const auto& [name, m] : r.materials) materials[name] = material_json(m);
  json timings = json::object();
  for (const auto& pt : r.timings) timings[pt.pass] = pt.ms;
  json stats = json::object();
  for (const auto& [k, v] : r.stats) stats[k] = v;
  double weft_total = 0;
  for (double l : r.row_lengths_mm) weft_total += l;
  const lang::MachineTimings& t = r.machine.timings;
  json out{
      {"piece", r.piece},
      {"recipe", r.recipe},
      {"shape", r.surface.empty() ? json{{"knitmap", r.knitmap}} : json{{"surface", r.surface}}},
      {"machine",
       {{"name", r.machine.name},
        {"warps", r.machine.warps},
        {"reed_pitch_mm", r.machine.reed_pitch_mm},
        {"motion_ms",
         {{"init", t.init_ms},
          {"lift", t.lift_ms},
          {"release_per_mm", t.release_ms_per_mm},
          {"shuttle", t.shuttle_ms},
          {"beat", t.beat_ms},
          {"end", t.end_ms},
          {"inlay", t.inlay_ms}}},
        {"row_ms", t.row_ms(r.stitch_height_mm)}}},
      {"warp_threads", r.warp_threads},
      {"weft_rows", r.weft_rows},
      {"stitch", {{"width_mm", r.stitch_width_mm}, {"height_mm", r.stitch_height_mm}}},
      {"warps", warps},
      {"center_warp", r.center_warp},
      {"weft", {{"material", r.weft_material}, {"row_lengths_mm", r.row_lengths_mm}, {"total_length_mm", weft_total}}},
      {"inlays", inlays},
      {"materials", materials},
      {"timings_ms", timings},
      {"stats", stats},
      {"estimated_weaving_min", r.estimated_weaving_min},
  };
  if (r.source) {
    out["source"] = source_json(*r.source, r.choice);
    if (r.choice) {
      json best = json::array();
      for (const auto& c : r.choice->best) {
        json e = spec_json(c.spec);
        e["family"] = c.family;
        e["score"] = score_json(c.score);
        best.push_back(e);
      }
      out["source_candidates"] = best;
    }
    json cuts = json::array();
    for (const auto& d : r.darts)
      cuts.push_back({{"from", vec_json(d.from)}, {"to", vec_json(d.to)}, {"length_mm", d.length_mm}, {"automatic", d.automatic}});
    out["darts"] = {{"count", r.darts.size()}, {"cuts", cuts}};
  }
  return out;
}

}  // namespace weave::pipeline
