#pragma once
// Whether a 3×3 block is a rotation, for every pose and mount read from a
// file (poses.txt, grid.yaml's sensor_to_ego): a scaled, sheared or mirrored
// matrix would move every point with no error (issue 35, item 6).
#include <Eigen/Core>
#include <Eigen/LU>
#include <cstdio>
#include <optional>
#include <string>

namespace wildocc {

// RELLIS-3D's poses are written to 10 digits; 1e-3 leaves room for a
// 6-digit file and still catches any real scale or shear.
inline constexpr double kRotationTolerance = 1e-3;

// Empty for a rotation; else what is wrong with it.
inline std::optional<std::string> rotation_problem(const Eigen::Matrix3d& r) {
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = r.determinant();
  if (off <= kRotationTolerance && det > 0) return std::nullopt;
  char text[160];
  std::snprintf(text, sizeof text, "not a rotation (max |RᵀR − I| = %.3g, det = %.3g)", off, det);
  return std::string(text);
}

}  // namespace wildocc
