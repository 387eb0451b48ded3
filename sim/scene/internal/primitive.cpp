#include "sim/scene/internal/primitive.h"

#include <cmath>
#include <utility>

#include <Eigen/LU>

#include "nav/core/errors.h"
#include "sim/scene/internal/accessor.h"
#include "sim/scene/internal/gltf_axes.h"

namespace semnav::sim::internal {

PrimitiveTransform MakePrimitiveTransform(const Eigen::Matrix4d& frame_from_node) {
  const Eigen::Matrix3d c = EnuFromGltf();
  PrimitiveTransform t;
  t.linear = c * frame_from_node.block<3, 3>(0, 0);
  t.offset = c * frame_from_node.block<3, 1>(0, 3);
  t.det = t.linear.determinant();
  t.normal_matrix = std::abs(t.det) > 0 ? Eigen::Matrix3d(t.linear.inverse().transpose()) : t.linear;
  return t;
}

std::optional<Mesh> ReadPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                                  const PrimitiveTransform& t, std::uint64_t max_elements,
                                  const std::string& file, const std::string& where) {
  const int mode = prim.mode == -1 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES) {
    static const char* kModes[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP",
                                   "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
    const std::string name = mode >= 0 && mode <= 6 ? kModes[mode] : "invalid";
    throw InputError(where + ": mode " + std::to_string(mode) + " (" + name +
                     ") not supported: semnav renders TRIANGLES only");
  }
  const auto attr = [&](const char* key) {
    const auto it = prim.attributes.find(key);
    return it == prim.attributes.end() ? -1 : it->second;
  };
  const int position_accessor = attr("POSITION");
  if (position_accessor < 0) return std::nullopt;  // glTF 2.0 s3.7.2.1: nothing to render
  AccessorSpec pos_spec;
  pos_spec.types = {TINYGLTF_TYPE_VEC3};
  const AccessorData positions = ReadAccessor(
      model, position_accessor, pos_spec, max_elements, file, where + ".POSITION");
  const std::size_t nv = positions.count;
  if (nv > 0xFFFFFFFFull) throw InputError(where + ": too many vertices");

  Mesh out;
  out.positions.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    const Eigen::Vector3d p = t.linear * Eigen::Vector3d(positions.at(i, 0), positions.at(i, 1), positions.at(i, 2)) + t.offset;
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 3.0e38) {
      throw InputError(where + ": vertex " + std::to_string(i) + " is not finite in world coordinates");
    }
    out.positions[i] = p.cast<float>();
  }
  if (const int a = attr("NORMAL"); a >= 0) {
    AccessorSpec spec;
    spec.types = {TINYGLTF_TYPE_VEC3};
    spec.allow_plain_ints = false;
    const AccessorData normals = ReadAccessor(model, a, spec, max_elements, file, where + ".NORMAL");
    if (normals.count != nv) {
      throw InputError(where + ": NORMAL has " + std::to_string(normals.count) +
                       " elements, POSITION " + std::to_string(nv));
    }
    out.normals.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      Eigen::Vector3d v = t.normal_matrix * Eigen::Vector3d(normals.at(i, 0), normals.at(i, 1), normals.at(i, 2));
      const double norm = v.norm();
      if (norm > 0 && std::isfinite(norm)) v /= norm; else v.setZero();
      out.normals[i] = v.cast<float>();
    }
  }
  for (int set = 0; set < 2; ++set) {
    const std::string key = "TEXCOORD_" + std::to_string(set);
    const int a = attr(key.c_str());
    if (a < 0) continue;
    AccessorSpec spec;
    spec.types = {TINYGLTF_TYPE_VEC2};
    const AccessorData uv = ReadAccessor(model, a, spec, max_elements, file, where + "." + key);
    if (uv.count != nv) {
      throw InputError(where + ": " + key + " has " + std::to_string(uv.count) +
                       " elements, POSITION " + std::to_string(nv));
    }
    auto& dst = set == 0 ? out.texcoords0 : out.texcoords1;
    dst.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) dst[i] = Eigen::Vector2f(static_cast<float>(uv.at(i, 0)), static_cast<float>(uv.at(i, 1)));
  }
  if (prim.indices >= 0) {
    out.indices = ReadIndices(model, prim.indices, max_elements, file, where + ".indices");
    for (std::size_t i = 0; i < out.indices.size(); ++i) {
      if (out.indices[i] >= nv) {
        throw InputError(file + ": accessors[" + std::to_string(prim.indices) + "]: index " +
                         std::to_string(out.indices[i]) + " at " + std::to_string(i) +
                         " out of range (" + std::to_string(nv) + " vertices, " + where.substr(file.size() + 2) + ")");
      }
    }
  } else if (prim.indices != -1) {
    throw InputError(where + ": indices accessor " + std::to_string(prim.indices) + " out of range");
  } else {
    out.indices.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) out.indices[i] = static_cast<std::uint32_t>(i);
  }
  if (out.indices.size() % 3 != 0) {
    throw InputError(where + ": " + std::to_string(out.indices.size()) +
                     " vertex indices do not form whole triangles");
  }
  if (t.det < 0) {
    for (std::size_t k = 0; k + 2 < out.indices.size(); k += 3) std::swap(out.indices[k + 1], out.indices[k + 2]);
  }
  return out;
}

}  // namespace semnav::sim::internal
