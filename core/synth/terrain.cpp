#include <algorithm>
#include <cmath>

#include "core/synth/scene.h"

namespace wildocc::synth {

Terrain::Terrain(Eigen::Vector2d origin, double cell, int nx, int ny)
    : origin_(origin), cell_(cell), nx_(nx), ny_(ny), heights_(static_cast<size_t>(nx) * ny, 0.0f),
      materials_(static_cast<size_t>(nx) * ny, raw::kGrass) {}

namespace {
struct CellCoords {
  int ix, iy;
  double u, v;
};
}  // namespace

static CellCoords locate(double x, double y, const Eigen::Vector2d& origin, double cell, int nx, int ny) {
  double fx = std::clamp((x - origin.x()) / cell, 0.0, nx - 1.000001);
  double fy = std::clamp((y - origin.y()) / cell, 0.0, ny - 1.000001);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  return {ix, iy, fx - ix, fy - iy};
}

double Terrain::height(double x, double y) const {
  const auto c = locate(x, y, origin_, cell_, nx_, ny_);
  const size_t i = static_cast<size_t>(c.iy) * nx_ + c.ix;
  const double h00 = heights_[i], h10 = heights_[i + 1], h01 = heights_[i + nx_], h11 = heights_[i + nx_ + 1];
  return (h00 * (1 - c.u) + h10 * c.u) * (1 - c.v) + (h01 * (1 - c.u) + h11 * c.u) * c.v;
}

Eigen::Vector2d Terrain::gradient(double x, double y) const {
  const auto c = locate(x, y, origin_, cell_, nx_, ny_);
  const size_t i = static_cast<size_t>(c.iy) * nx_ + c.ix;
  const double h00 = heights_[i], h10 = heights_[i + 1], h01 = heights_[i + nx_], h11 = heights_[i + nx_ + 1];
  const double gx = ((h10 - h00) * (1 - c.v) + (h11 - h01) * c.v) / cell_;
  const double gy = ((h01 - h00) * (1 - c.u) + (h11 - h10) * c.u) / cell_;
  return {gx, gy};
}

Eigen::Vector3d Terrain::normal(double x, double y) const {
  const Eigen::Vector2d g = gradient(x, y);
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

uint16_t Terrain::material(double x, double y) const {
  const int ix = std::clamp(static_cast<int>(std::lround((x - origin_.x()) / cell_)), 0, nx_ - 1);
  const int iy = std::clamp(static_cast<int>(std::lround((y - origin_.y()) / cell_)), 0, ny_ - 1);
  return materials_[static_cast<size_t>(iy) * nx_ + ix];
}

bool Terrain::covers(double x, double y) const {
  const Eigen::Vector2d mx = max();
  return x >= origin_.x() && y >= origin_.y() && x <= mx.x() && y <= mx.y();
}

void Terrain::finish() {
  double worst = 0;
  for (int iy = 0; iy + 1 < ny_; ++iy)
    for (int ix = 0; ix + 1 < nx_; ++ix) {
      const size_t i = static_cast<size_t>(iy) * nx_ + ix;
      const double gx = std::max(std::abs(heights_[i + 1] - heights_[i]), std::abs(heights_[i + nx_ + 1] - heights_[i + nx_]));
      const double gy = std::max(std::abs(heights_[i + nx_] - heights_[i]), std::abs(heights_[i + nx_ + 1] - heights_[i + 1]));
      worst = std::max(worst, std::hypot(gx, gy) / cell_);
    }
  lipschitz_ = worst + 1e-3;
}

}  // namespace wildocc::synth
