// `semnav scene info FILE [--class-rules RULES.yaml] [--json]`: what the loader makes of a
// scene (sim/scene/loader.h): node, mesh and triangle counts per semantic class, untagged
// geometry, variants, animations with their durations, actors, routes with their lengths,
// bounds and the geo-reference. A bad file is one line on stderr and exit code 2.

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "eval/cli/app.h"
#include "sim/scene/loader.h"

namespace semnav::cli {
namespace {

struct SceneInfoArgs {
  std::string scene;
  std::string class_rules;
  bool json = false;
};

struct ClassCounts {
  int nodes = 0;
  int meshes = 0;
  std::uint64_t triangles = 0;
  std::set<std::uint32_t> instances;
};

double RouteLength(const sim::Route& route) {
  double length = 0.0;
  for (std::size_t i = 1; i < route.points_enu.size(); ++i) {
    length += (route.points_enu[i] - route.points_enu[i - 1]).norm();
  }
  if (route.closed && route.points_enu.size() > 2) {
    length += (route.points_enu.front() - route.points_enu.back()).norm();
  }
  return length;
}

std::string Fixed(double v, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

// Counts shared by the text and JSON output.
struct Summary {
  std::map<int, ClassCounts> classes;  // keyed by label index, so Void (255) comes last
  std::uint64_t triangles = 0;
  Eigen::AlignedBox3d bounds;          // all geometry at scene time 0, ENU [m]
  std::map<std::string, std::pair<int, std::uint64_t>> per_variant;  // meshes, triangles
  std::uint64_t untagged_triangles = 0;
};

Summary Summarize(const sim::Scene& scene) {
  Summary s;
  for (const sim::NodeInfo& node : scene.nodes) {
    if (node.triangles > 0 || node.semantic_class != SemanticClass::kVoid) {
      ++s.classes[LabelIndex(node.semantic_class)].nodes;
    }
  }
  for (const sim::Mesh& mesh : scene.meshes) {
    const std::uint64_t triangles = mesh.indices.size() / 3;
    ClassCounts& c = s.classes[LabelIndex(mesh.semantic_class)];
    ++c.meshes;
    c.triangles += triangles;
    if (mesh.instance_id != 0) c.instances.insert(mesh.instance_id);
    s.triangles += triangles;
    if (mesh.semantic_class == SemanticClass::kVoid) s.untagged_triangles += triangles;
    const Eigen::Affine3d world_from_frame =
        mesh.actor >= 0 ? scene.actors[static_cast<std::size_t>(mesh.actor)].WorldFromActor(0.0)
                        : Eigen::Affine3d::Identity();
    for (const auto& p : mesh.positions) s.bounds.extend(world_from_frame * p.cast<double>());
    if (!mesh.variant.empty()) {
      auto& v = s.per_variant[mesh.variant];
      ++v.first;
      v.second += triangles;
    }
  }
  return s;
}

void Print(const sim::Scene& scene) {
  const Summary summary = Summarize(scene);
  const auto& classes = summary.classes;
  const auto& bounds = summary.bounds;
  const auto& per_variant = summary.per_variant;
  const std::uint64_t total = summary.triangles;
  const std::uint64_t untagged_triangles = summary.untagged_triangles;

  std::cout << "scene        " << scene.source << "\n";
  std::cout << "nodes        " << scene.nodes.size() << "\n";
  std::cout << "meshes       " << scene.meshes.size() << " (" << total << " triangles)\n";
  std::cout << "materials    " << scene.materials.size() << ", textures " << scene.textures.size() << "\n";
  if (scene.geo_reference) {
    std::cout << "geo-ref      lat " << Fixed(scene.geo_reference->lat_deg, 7) << " lon "
              << Fixed(scene.geo_reference->lon_deg, 7) << " h " << Fixed(scene.geo_reference->h_m)
              << " m\n";
  } else {
    std::cout << "geo-ref      none\n";
  }
  if (!bounds.isEmpty()) {
    std::cout << "bounds (ENU, t = 0) [m]  min " << Fixed(bounds.min().x()) << " "
              << Fixed(bounds.min().y()) << " " << Fixed(bounds.min().z()) << "  max "
              << Fixed(bounds.max().x()) << " " << Fixed(bounds.max().y()) << " "
              << Fixed(bounds.max().z()) << "\n";
  }
  std::cout << "classes      (nodes, meshes, triangles, instances)\n";
  for (const auto& [index, c] : classes) {
    const auto cls = SemanticClassFromIndex(index);
    char line[128];
    std::snprintf(line, sizeof line, "  %-12s %8d %8d %12llu %8zu\n", std::string(Name(*cls)).c_str(),
                  c.nodes, c.meshes, static_cast<unsigned long long>(c.triangles), c.instances.size());
    std::cout << line;
  }
  std::cout << "untagged     " << scene.untagged.size() << " meshes, " << untagged_triangles
            << " triangles";
  for (std::size_t i = 0; i < std::min<std::size_t>(scene.untagged.size(), 5); ++i) {
    std::cout << (i == 0 ? ": " : ", ") << scene.untagged[i];
  }
  if (scene.untagged.size() > 5) std::cout << ", ...";
  std::cout << "\n";
  std::cout << "variants     " << scene.variants.size() << "\n";
  for (const sim::Variant& v : scene.variants) {
    const auto it = per_variant.find(v.name);
    std::cout << "  " << v.name << (v.group.empty() ? "" : " (" + v.group + ")") << ": "
              << (it == per_variant.end() ? 0 : it->second.first) << " meshes, "
              << (it == per_variant.end() ? 0 : it->second.second) << " triangles\n";
  }
  std::cout << "animations   " << scene.animations.size() << ", actors " << scene.actors.size() << "\n";
  for (const sim::AnimationInfo& a : scene.animations) {
    std::cout << "  " << a.name << ": " << Fixed(a.duration_s) << " s, " << a.channels << " channels\n";
  }
  std::cout << "routes       " << scene.routes.size() << "\n";
  for (const sim::Route& r : scene.routes) {
    std::cout << "  " << r.name << ": " << Fixed(RouteLength(r), 1) << " m, " << r.points_enu.size()
              << " points, " << (r.closed ? "closed" : "open") << ", lane offset "
              << Fixed(r.lane_offset_m, 2) << " m, speed limit " << Fixed(r.speed_limit_m_s, 1)
              << " m/s\n";
  }
}

nlohmann::json ToJson(const sim::Scene& scene) {
  const Summary summary = Summarize(scene);
  const auto& classes = summary.classes;
  const auto& bounds = summary.bounds;
  const auto& per_variant = summary.per_variant;
  const std::uint64_t total = summary.triangles;
  nlohmann::json out;
  out["scene"] = scene.source;
  out["nodes"] = scene.nodes.size();
  out["meshes"] = scene.meshes.size();
  out["triangles"] = total;
  out["materials"] = scene.materials.size();
  out["textures"] = scene.textures.size();
  out["classes"] = nlohmann::json::object();
  for (const auto& [index, c] : classes) {
    out["classes"][std::string(Name(*SemanticClassFromIndex(index)))] = {
        {"nodes", c.nodes}, {"meshes", c.meshes}, {"triangles", c.triangles},
        {"instances", c.instances.size()}};
  }
  out["untagged"] = {{"meshes", scene.untagged.size()},
                     {"triangles", summary.untagged_triangles},
                     {"names", scene.untagged}};
  out["variants"] = nlohmann::json::array();
  for (const sim::Variant& v : scene.variants) {
    const auto it = per_variant.find(v.name);
    out["variants"].push_back({{"name", v.name}, {"group", v.group},
                               {"meshes", it == per_variant.end() ? 0 : it->second.first},
                               {"triangles", it == per_variant.end() ? 0 : it->second.second}});
  }
  out["animations"] = nlohmann::json::array();
  for (const sim::AnimationInfo& a : scene.animations) {
    out["animations"].push_back({{"name", a.name}, {"duration_s", a.duration_s}, {"channels", a.channels}});
  }
  out["actors"] = nlohmann::json::array();
  for (const sim::Actor& a : scene.actors) {
    out["actors"].push_back({{"name", a.name}, {"variant", a.variant}, {"duration_s", a.duration_s}});
  }
  out["routes"] = nlohmann::json::array();
  for (const sim::Route& r : scene.routes) {
    out["routes"].push_back({{"name", r.name}, {"closed", r.closed}, {"points", r.points_enu.size()},
                             {"length_m", RouteLength(r)}, {"lane_offset_m", r.lane_offset_m},
                             {"speed_limit_m_s", r.speed_limit_m_s}});
  }
  if (bounds.isEmpty()) {
    out["bounds_m"] = nullptr;
  } else {
    out["bounds_m"] = {{"min", {bounds.min().x(), bounds.min().y(), bounds.min().z()}},
                       {"max", {bounds.max().x(), bounds.max().y(), bounds.max().z()}}};
  }
  if (scene.geo_reference) {
    out["geo_reference"] = {{"lat", scene.geo_reference->lat_deg},
                            {"lon", scene.geo_reference->lon_deg},
                            {"h", scene.geo_reference->h_m}};
  } else {
    out["geo_reference"] = nullptr;
  }
  return out;
}

}  // namespace

void RegisterSceneInfoCommand(CLI::App& app, Context& context) {
  CLI::App* scene = app.get_subcommand("scene");  // created in Run (app.cpp)
  SceneInfoArgs* args = &context.Hold<SceneInfoArgs>();
  CLI::App* cmd = AddCommand(*scene, "info", "Print counts per class, routes, variants, animations");
  cmd->add_option("scene", args->scene, "Scene file (.glb/.gltf)")->required();
  cmd->add_option("--class-rules", args->class_rules,
                  "YAML regex rules naming classes of untagged geometry");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([&context, args] {
    context.RejectOverrides("scene info");
    sim::SceneLoadOptions options;
    options.class_rules = args->class_rules;
    const sim::Scene scene = sim::LoadScene(args->scene, options);
    if (args->json) {
      std::cout << ToJson(scene).dump(2) << "\n";
    } else {
      Print(scene);
    }
  });
}

}  // namespace semnav::cli
