#pragma once
// Geometry of one glTF mesh primitive (glTF 2.0 s3.7.2): POSITION, NORMAL, TEXCOORD_0/1 and
// indices read through the checked accessor reader, moved into the ENU frame of the node's
// world or actor and validated (finite vertices, indices in range, whole triangles).

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <tiny_gltf.h>

#include "sim/scene/scene.h"

namespace semnav::sim::internal {

/// The transform applied to the vertices of one node's mesh.
struct PrimitiveTransform {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();  // C * upper 3x3 of frame_from_node
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();      // C * translation of frame_from_node [m]
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Identity();  // inverse transpose of linear
  double det = 1.0;  // det(linear); < 0 mirrors, so triangle winding is flipped
};

/// The transform p_enu = C * frame_from_node * p_gltf (C = EnuFromGltf) of a node whose 4x4
/// `frame_from_node` (glTF axes) maps it to the world or its actor's anchor frame. For a
/// singular linear part the normal matrix is the linear part itself. Never throws.
PrimitiveTransform MakePrimitiveTransform(const Eigen::Matrix4d& frame_from_node);

/// Reads primitive `prim` (`where` names it, e.g. "f.gltf: meshes[0]: primitives[1]") into a
/// Mesh holding only geometry: positions [m] and unit normals in the frame of `transform`,
/// texture coordinates, and 3 indices per triangle (generated 0..n-1 without an indices
/// accessor; winding flipped when transform.det < 0). Name, class, material, actor and
/// variant are left at their defaults. Returns nullopt for a primitive without POSITION
/// (nothing to render, glTF 2.0 s3.7.2.1). Accessors hold at most `max_elements` elements.
/// Throws InputError naming the primitive (or "<file>: accessors[i]" for an index out of
/// range) for a mode other than TRIANGLES, more than 2^32-1 vertices, a vertex that is not
/// finite in the target frame, attribute counts that differ from POSITION or an index count
/// that is not a multiple of 3.
std::optional<Mesh> ReadPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                                  const PrimitiveTransform& transform, std::uint64_t max_elements,
                                  const std::string& file, const std::string& where);

}  // namespace semnav::sim::internal
