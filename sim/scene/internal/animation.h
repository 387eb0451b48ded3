#pragma once
// glTF animations (glTF 2.0 s3.11) read into ENU channels per node: keyframe times, TRS
// values and interpolation, every accessor checked.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "sim/scene/scene.h"

namespace semnav::sim::internal {

/// The animations of a model.
struct GltfAnimations {
  std::vector<AnimationInfo> clips;  // one per glTF animation, in file order (Scene::animations)
  // node index -> its translation/rotation/scale channels, values in ENU axes; a later clip
  // animating the same node property is ignored (all clips play together).
  std::map<int, std::vector<AnimationChannel>> channels_by_node;
};

/// Reads every animation of `model`: translation/rotation/scale channels (weights and
/// extension paths are skipped), LINEAR/STEP/CUBICSPLINE samplers with non-decreasing float
/// times [s]; translations and quaternions are turned into ENU axes (q_enu = C q C^-1), scales
/// permuted. Accessors hold at most `max_elements` elements. Throws InputError naming
/// "<file>: animations[i].channels[j]" or ".samplers[k]" for out-of-range nodes or samplers,
/// unknown interpolation, decreasing times, output counts that do not match, fewer than 2
/// CUBICSPLINE keyframes or a zero quaternion.
GltfAnimations ReadAnimations(const tinygltf::Model& model, const std::string& file,
                              std::uint64_t max_elements);

}  // namespace semnav::sim::internal
