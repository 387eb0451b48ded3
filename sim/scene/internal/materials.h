#pragma once
// glTF materials and their base-colour textures (images, samplers) converted into
// Scene::materials and Scene::textures, each converted once however many primitives use it.

#include <cstdint>
#include <string>
#include <unordered_map>

#include <tiny_gltf.h>

#include "sim/scene/loader.h"
#include "sim/scene/scene.h"

namespace semnav::sim::internal {

/// Converts materials of one model on demand and appends them, with their textures, to a
/// Scene. Holds references to `model`, `file`, `options` and `scene`, which must outlive it.
class MaterialReader {
 public:
  MaterialReader(const tinygltf::Model& model, const std::string& file,
                 const SceneLoadOptions& options, Scene& scene);

  /// Index into Scene::materials of glTF material `index` (converted on first use): name,
  /// double-sidedness, finite linear baseColorFactor (4 numbers) and the baseColorTexture on
  /// TEXCOORD_0 or _1, decoded (PNG/JPEG, at most options.max_image_pixels; all decoded
  /// textures together within options.max_total_image_bytes) with its sampler's wrap modes.
  /// `where` names the using primitive for an out-of-range index. Throws InputError naming the
  /// material, texture, image, bufferView or sampler at fault.
  int MaterialFor(int index, const std::string& where);

 private:
  // Index into Scene::textures of glTF texture `index`, -1 when it has only an extension
  // source (no base image).
  int TextureFor(int index, const std::string& where);

  const tinygltf::Model& model_;
  const std::string& file_;
  const SceneLoadOptions& options_;
  Scene* scene_;
  std::unordered_map<int, int> material_map_, texture_map_;  // glTF index -> Scene index
  std::uint64_t image_bytes_ = 0;  // [bytes] decoded so far
};

}  // namespace semnav::sim::internal
