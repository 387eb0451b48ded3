#pragma once
// The fixed change of axes from glTF (y up, -z forward) to the scene's ENU frame
// (docs/scene_conventions.md).

#include <Eigen/Core>

namespace semnav::sim::internal {

/// C with p_enu = C p_gltf = (x, -z, y) (docs/scene_conventions.md); a rotation, so
/// C^-1 = C^T. Transforms convert as C T C^-1.
inline Eigen::Matrix3d EnuFromGltf() {
  Eigen::Matrix3d c;
  c << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return c;
}

}  // namespace semnav::sim::internal
