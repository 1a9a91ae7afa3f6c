#pragma once
// Renders the camera image of the scene by ray casting through the RELLIS
// lens model (distortion included): class-dependent colour, a procedural
// texture, Lambert shading under a fixed sun, sky and haze.
#include <cstdint>
#include <vector>

#include "core/rellis/calibration.h"
#include "core/synth/scene.h"

namespace wildocc::synth {

struct RenderedImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;       // row-major, 3 bytes a pixel
  std::vector<uint16_t> labels;   // raw class per pixel, 0 for sky
  std::vector<float> depth;       // metres along the ray, 0 for sky
};

// Unit rays of every pixel in the optical frame, computed once per lens.
struct PixelRays {
  explicit PixelRays(const CameraModel& camera);
  int width, height;
  std::vector<Eigen::Vector3d> rays;
};

RenderedImage render_camera(const Scene& scene, const Eigen::Isometry3d& world_from_camera, const PixelRays& rays);
std::vector<unsigned char> encode_jpeg(const RenderedImage& image, int quality);

}  // namespace wildocc::synth
