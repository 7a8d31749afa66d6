// The surface catalogue (see surfaces.hpp).
#include "weave/lang/surfaces.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "weave/diag/diagnostics.hpp"

namespace weave::lang {
namespace {

constexpr double kBig = 1e5;  // 100 m: anything larger is a unit mistake
constexpr double kPi = 3.14159265358979323846;

double at(const std::map<std::string, double>& p, const char* k) {
  auto it = p.find(k);
  return it == p.end() ? 0.0 : it->second;
}

SurfaceParam length(std::string_view name) { return {name, "length", false, 0, 0, kBig}; }
SurfaceParam signed_length(std::string_view name, double fallback) { return {name, "length", true, fallback, -kBig, kBig}; }
SurfaceParam angle(std::string_view name, double fallback, double max) { return {name, "angle", true, fallback, 0, max}; }

}  // namespace

const std::vector<SurfaceInfo>& surface_catalogue() {
  static const std::vector<SurfaceInfo> table{
      {"mesh", SurfaceKind::mesh_file, {{"path", "string"}, {"units", "unit", true}, {"scale", "number", true, 1}}, nullptr},
      {"hemisphere", SurfaceKind::hemisphere, {length("radius")},
       [](const std::map<std::string, double>& p) { return kPi * at(p, "radius"); }},
      {"cap", SurfaceKind::cap, {length("radius"), angle("angle", 90, 180)},
       [](const std::map<std::string, double>& p) { return at(p, "radius") * at(p, "angle") * kPi / 180.0; }},
      {"cylinder", SurfaceKind::cylinder, {length("radius"), angle("angle", 180, 360), length("length")},
       [](const std::map<std::string, double>& p) {
         return std::max(at(p, "length"), at(p, "radius") * at(p, "angle") * kPi / 180.0);
       }},
      {"plate", SurfaceKind::plate, {length("width"), length("height")},
       [](const std::map<std::string, double>& p) { return std::max(at(p, "width"), at(p, "height")); }},
      {"saddle", SurfaceKind::saddle, {length("width"), length("height"), signed_length("depth", 20)},
       [](const std::map<std::string, double>& p) {
         return 1.5 * std::max(at(p, "width"), at(p, "height")) + at(p, "depth");
       }},
      {"triple_peak", SurfaceKind::triple_peak, {length("width"), length("height"), signed_length("peak", 30)},
       [](const std::map<std::string, double>& p) {
         return std::max(at(p, "width"), at(p, "height")) + 2 * at(p, "peak");
       }},
  };
  return table;
}

const SurfaceInfo* find_surface(std::string_view name) {
  for (const auto& s : surface_catalogue())
    if (s.name == name) return &s;
  return nullptr;
}

const SurfaceInfo& surface_info(SurfaceKind kind) {
  for (const auto& s : surface_catalogue())
    if (s.kind == kind) return s;
  WEAVE_ASSERT(false, "surface kind missing from the catalogue");
  return surface_catalogue().front();
}

std::vector<std::string> surface_names() {
  std::vector<std::string> out;
  for (const auto& s : surface_catalogue()) out.emplace_back(s.name);
  return out;
}

std::string mesh_extension(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  const auto dot = name.find_last_of('.');
  if (dot == std::string::npos || dot == 0) return "";
  std::string e = name.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

std::string mesh_file_problem(const std::string& path) {
  const diag::InputProblem problem = diag::input_problem(path);
  if (!problem.why.empty()) return problem.why;
  const std::string ext = mesh_extension(path);
  if (ext.empty()) return "the file name has no extension; name it .obj, .off, .ply or .stl after its format";
  if (ext != "obj" && ext != "off" && ext != "ply" && ext != "stl")
    return "unknown mesh format `." + ext + "`; use .obj, .off, .ply or .stl";
  if (problem.missing) return "the file does not exist";
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) == 0 && !ec) return "the file is empty (0 bytes)";
  return "";
}

}  // namespace weave::lang
