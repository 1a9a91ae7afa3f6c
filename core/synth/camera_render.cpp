#include "core/synth/camera_render.h"

#include <tbb/parallel_for.h>

// jpeglib.h needs <cstdio> before it.
#include <cstdio>
#include <jpeglib.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdlib>
#include <string>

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

namespace {
// libjpeg reports errors by calling error_exit, which must not return:
// jump back to encode_jpeg (C++ exceptions must not cross the C library).
struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf back;
  char message[JMSG_LENGTH_MAX];
};

void jpeg_error_exit(j_common_ptr info) {
  auto* error = reinterpret_cast<JpegError*>(info->err);
  (*info->err->format_message)(info, error->message);
  std::longjmp(error->back, 1);
}
}  // namespace

// libjpeg-turbo directly, not OpenCV's imgcodecs: the same library underneath
// (the bytes are the same), without the 0.10 s imgcodecs' 140 libraries add to
// every start of a program linking core (measured: an empty main).
std::vector<unsigned char> encode_jpeg(const RenderedImage& image, int quality) {
  jpeg_compress_struct info{};
  JpegError error{};
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = jpeg_error_exit;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  if (setjmp(error.back)) {
    jpeg_destroy_compress(&info);
    std::free(buffer);
    throw Error(std::string("JPEG encoding failed: ") + error.message);
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, &buffer, &size);
  info.image_width = static_cast<JDIMENSION>(image.width);
  info.image_height = static_cast<JDIMENSION>(image.height);
  info.input_components = 3;
  info.in_color_space = JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, quality, TRUE);
  jpeg_start_compress(&info, TRUE);
  const auto stride = static_cast<size_t>(image.width) * 3;
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = const_cast<uint8_t*>(image.rgb.data() + info.next_scanline * stride);
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  std::vector<unsigned char> jpeg(buffer, buffer + size);
  jpeg_destroy_compress(&info);
  std::free(buffer);
  return jpeg;
}

}  // namespace wildocc::synth
