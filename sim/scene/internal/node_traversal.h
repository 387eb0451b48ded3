#pragma once
// The node hierarchy of a parsed glTF model turned into Scene records: scene roots, forest
// checks, inherited transforms, semantic tags and instance ids, variants, animated actors and
// the meshes of every node with their classes (tags, else class rules) and materials
// (docs/scene_conventions.md).

#include <map>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "sim/scene/class_rules.h"
#include "sim/scene/loader.h"
#include "sim/scene/scene.h"

namespace semnav::sim::internal {

/// The nodes a model's scene starts from.
struct SceneRoots {
  int scene_index = -1;    // selected glTF scene (defaultScene, else 0), -1 = the model has none
  std::vector<int> nodes;  // its root nodes; without a scene every node that is nobody's child
};

/// The roots of the default scene (scene 0 when none is set). Throws InputError "<file>: scene
/// N out of range" or "<file>: scenes[s].nodes[i]: node N out of range".
SceneRoots FindSceneRoots(const tinygltf::Model& model, const std::string& file);

/// Converts the node forest below `roots` into `scene`: appends scene.nodes (one per visited
/// node, depth first in file order), scene.meshes (vertices in ENU world coordinates [m], or
/// in the actor frame for animated subtrees), scene.actors (rest chain in ENU plus the
/// `channels_by_node` of ReadAnimations), scene.materials, scene.textures, scene.variants seen
/// on nodes and scene.untagged (meshes neither tagged nor matched by `rules`). Instance ids
/// the loader assigns start above every explicit extras.instance_id. Throws InputError naming
/// the node, mesh, primitive or material for: a graph that is not a forest, hierarchies deeper
/// than options.max_node_depth, malformed transforms or tags, out-of-range indices, more than
/// options.max_triangles triangles, or exhausted 32-bit instance ids.
void ConvertNodes(const tinygltf::Model& model, const std::string& file,
                  const SceneLoadOptions& options, const ClassRules& rules,
                  const std::map<int, std::vector<AnimationChannel>>& channels_by_node,
                  const std::vector<int>& roots, Scene& scene);

}  // namespace semnav::sim::internal
