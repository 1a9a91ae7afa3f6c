#include "core/synth/camera_render.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.h"
#include "core/synth/lidar.h"
#include "core/synth/random.h"

namespace wildocc::synth {

namespace {

const Eigen::Vector3d kSun = Eigen::Vector3d(0.45, 0.25, 0.86).normalized();

Rgb terrain_albedo(uint16_t material) {
  switch (material) {
    case raw::kGrass: return {82, 116, 48};
    case raw::kDirt: return {134, 104, 74};
    case raw::kMud: return {86, 66, 46};
    case raw::kPuddle: return {96, 108, 118};
    default: return {120, 120, 120};
  }
}

Eigen::Vector3d sky(const Eigen::Vector3d& dir) {
  const double up = std::clamp(dir.z(), 0.0, 1.0);
  return (1 - up) * Eigen::Vector3d(205, 220, 236) + up * Eigen::Vector3d(104, 146, 212);
}

Eigen::Vector3d shade(const Scene& scene, const Hit& hit, const Eigen::Vector3d& p, const Eigen::Vector3d& dir) {
  const Rgb albedo = hit.object < 0 ? terrain_albedo(hit.raw_class) : hit.albedo;
  const uint64_t seed = scene.config().seed + 97 + static_cast<uint64_t>(hit.raw_class);
  const double texture = 0.78 + 0.22 * fractal_noise(seed, p.x() * 5 + p.z() * 2, p.y() * 5 - p.z() * 3, 3);
  const double light = 0.45 + 0.55 * std::max(0.0, hit.normal.dot(kSun));
  Eigen::Vector3d colour = Eigen::Vector3d(albedo[0], albedo[1], albedo[2]) * texture * light;
  if (hit.object < 0 && hit.raw_class == raw::kPuddle) colour = 0.5 * colour + 0.5 * sky(dir - 2 * dir.z() * Eigen::Vector3d::UnitZ());
  const double haze = 1.0 - std::exp(-hit.t / 180.0);
  return (1 - haze) * colour + haze * sky(dir);
}

}  // namespace

PixelRays::PixelRays(const CameraModel& camera) : width(camera.width), height(camera.height) {
  rays.resize(static_cast<size_t>(width) * height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) rays[static_cast<size_t>(v) * width + u] = camera.ray(u, v);
}

RenderedImage render_camera(const Scene& scene, const Eigen::Isometry3d& world_from_camera, const PixelRays& rays) {
  RenderedImage image;
  image.width = rays.width;
  image.height = rays.height;
  const size_t n = static_cast<size_t>(rays.width) * rays.height;
  image.rgb.assign(n * 3, 0);
  image.labels.assign(n, 0);
  image.depth.assign(n, 0.0f);
  const Eigen::Vector3d origin = world_from_camera.translation();
  const AzimuthIndex index(scene, origin, 150.0);
  tbb::parallel_for(tbb::blocked_range<int>(0, rays.height), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v != rows.end(); ++v)
      for (int u = 0; u < rays.width; ++u) {
        const size_t px = static_cast<size_t>(v) * rays.width + u;
        const Eigen::Vector3d dir = world_from_camera.linear() * rays.rays[px];
        Eigen::Vector3d colour = sky(dir);
        if (auto hit = scene.intersect(origin, dir, 150.0, &index.candidates(dir), nullptr)) {
          colour = shade(scene, *hit, origin + hit->t * dir, dir);
          image.labels[px] = hit->raw_class;
          image.depth[px] = static_cast<float>(hit->t);
        }
        for (int ch = 0; ch < 3; ++ch)
          image.rgb[px * 3 + static_cast<size_t>(ch)] = static_cast<uint8_t>(std::clamp(colour[ch], 0.0, 255.0));
      }
  });
  return image;
}

std::vector<unsigned char> encode_jpeg(const RenderedImage& image, int quality) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<unsigned char> jpeg;
  if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality})) throw Error("JPEG encoding failed");
  return jpeg;
}

}  // namespace wildocc::synth
