#include "sim/scene/internal/animation.h"

#include <algorithm>
#include <set>
#include <utility>

#include "nav/core/errors.h"
#include "sim/scene/internal/accessor.h"
#include "sim/scene/internal/gltf_axes.h"

namespace semnav::sim::internal {

GltfAnimations ReadAnimations(const tinygltf::Model& model, const std::string& file,
                              std::uint64_t max_elements) {
  GltfAnimations result;
  const Eigen::Matrix3d c = EnuFromGltf();
  std::set<std::pair<int, AnimationChannel::Path>> seen;
  for (std::size_t ai = 0; ai < model.animations.size(); ++ai) {
    const tinygltf::Animation& anim = model.animations[ai];
    const std::string awhere = file + ": animations[" + std::to_string(ai) + "]";
    AnimationInfo info;
    info.name = anim.name.empty() ? "animations[" + std::to_string(ai) + "]" : anim.name;
    for (std::size_t ci = 0; ci < anim.channels.size(); ++ci) {
      const tinygltf::AnimationChannel& ch = anim.channels[ci];
      const std::string cwhere = awhere + ".channels[" + std::to_string(ci) + "]";
      AnimationChannel out;
      if (ch.target_path == "translation") {
        out.path = AnimationChannel::Path::kTranslation;
      } else if (ch.target_path == "rotation") {
        out.path = AnimationChannel::Path::kRotation;
      } else if (ch.target_path == "scale") {
        out.path = AnimationChannel::Path::kScale;
      } else {
        continue;  // "weights" (morph targets) and extension paths are not rendered
      }
      if (ch.target_node < 0 || static_cast<std::size_t>(ch.target_node) >= model.nodes.size()) {
        throw InputError(cwhere + ": target node " + std::to_string(ch.target_node) +
                         " out of range");
      }
      if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= anim.samplers.size()) {
        throw InputError(cwhere + ": sampler " + std::to_string(ch.sampler) + " out of range");
      }
      const tinygltf::AnimationSampler& sampler = anim.samplers[static_cast<std::size_t>(ch.sampler)];
      const std::string swhere = awhere + ".samplers[" + std::to_string(ch.sampler) + "]";
      if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty()) {
        out.interpolation = Interpolation::kLinear;
      } else if (sampler.interpolation == "STEP") {
        out.interpolation = Interpolation::kStep;
      } else if (sampler.interpolation == "CUBICSPLINE") {
        out.interpolation = Interpolation::kCubicSpline;
      } else {
        throw InputError(swhere + ": unknown interpolation '" + sampler.interpolation + "'");
      }
      AccessorSpec in_spec;
      in_spec.types = {TINYGLTF_TYPE_SCALAR};
      in_spec.component_types = {TINYGLTF_COMPONENT_TYPE_FLOAT};
      const AccessorData input = ReadAccessor(model, sampler.input, in_spec,
                                                        max_elements, file,
                                                        swhere + ".input");
      for (std::size_t k = 0; k < input.count; ++k) {
        // Non-decreasing: an accessor without bufferView is all zeros, and valid.
        if (k > 0 && input.values[k] < input.values[k - 1]) {
          throw InputError(swhere + ".input: keyframe times decrease at " +
                           std::to_string(k));
        }
      }
      AccessorSpec out_spec;
      const bool rotation = out.path == AnimationChannel::Path::kRotation;
      out_spec.types = {rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3};
      out_spec.allow_plain_ints = false;
      if (!rotation) {
        out_spec.component_types = {TINYGLTF_COMPONENT_TYPE_FLOAT};
      } else {
        out_spec.component_types = {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                    TINYGLTF_COMPONENT_TYPE_SHORT};
      }
      const AccessorData output = ReadAccessor(model, sampler.output, out_spec,
                                                         max_elements, file,
                                                         swhere + ".output");
      const bool cubic = out.interpolation == Interpolation::kCubicSpline;
      const std::size_t expected = input.count * (cubic ? 3 : 1);
      if (output.count != expected) {
        throw InputError(swhere + ": output has " + std::to_string(output.count) +
                         " elements, expected " + std::to_string(expected));
      }
      if (cubic && input.count < 2) {
        throw InputError(swhere + ": CUBICSPLINE needs at least 2 keyframes");
      }
      out.times_s = input.values;
      out.values.resize(output.count);
      for (std::size_t k = 0; k < output.count; ++k) {
        const Eigen::Vector3d v(output.at(k, 0), output.at(k, 1), output.at(k, 2));
        switch (out.path) {
          case AnimationChannel::Path::kTranslation: {
            const Eigen::Vector3d e = c * v;
            out.values[k] = Eigen::Vector4d(e.x(), e.y(), e.z(), 0.0);
            break;
          }
          case AnimationChannel::Path::kScale:
            out.values[k] = Eigen::Vector4d(v.x(), v.z(), v.y(), 0.0);
            break;
          case AnimationChannel::Path::kRotation: {
            // q_enu = C q C^-1: the vector part turns with C, w stays (linear, so tangents
            // of CUBICSPLINE convert the same way).
            const Eigen::Vector3d e = c * v;
            out.values[k] = Eigen::Vector4d(e.x(), e.y(), e.z(), output.at(k, 3));
            if (!cubic || k % 3 == 1) {
              if (out.values[k].norm() < 1e-6) {
                throw InputError(swhere + ".output: rotation " + std::to_string(k) +
                                 " is not a unit quaternion");
              }
            }
            break;
          }
        }
      }
      info.duration_s = std::max(info.duration_s, out.times_s.back());
      ++info.channels;
      // All clips play together; a later clip animating the same property is ignored.
      if (!seen.insert({ch.target_node, out.path}).second) continue;
      result.channels_by_node[ch.target_node].push_back(std::move(out));
    }
    result.clips.push_back(std::move(info));
  }
  return result;
}

}  // namespace semnav::sim::internal
