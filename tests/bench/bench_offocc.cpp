// Prints OFFOcc's inference latency and peak memory per scan on this machine
// (CPU, or CUDA when LibTorch has it), for a config and modality:
//   bench_offocc tiny|paper lidar|camera|fusion [THREADS]
// Inputs are random tensors of the config's shapes (the data loader's time
// is not included; `wildocc infer` prints the whole per-scan time).
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/offocc/model/offocc_model.h"

using namespace wildocc;

static double peak_rss_gb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key)
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb * 1024 / 1e9;
    }
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_offocc tiny|paper lidar|camera|fusion [THREADS]\n");
    return 2;
  }
  const std::string name = argv[1], modality = argv[2];
  if (argc > 3) torch::set_num_threads(std::stoi(argv[3]));
  OffoccConfig c;  // tiny; the paper's differences, as OffoccConfig::paper() (core/offocc/offocc_config.cpp)
  if (name == "paper") {
    c.resnet_depth = 101, c.resnet_width = 64, c.image_height = 896, c.image_width = 1600, c.fpn_channels = 256;
    c.context_channels = 80, c.depth_step = 0.5, c.voxel_channels = 64;
  }
  const Modality m = modality == "lidar" ? Modality::Lidar : modality == "camera" ? Modality::Camera : Modality::Fusion;
  const torch::Device device = torch::cuda::is_available() ? torch::kCUDA : torch::kCPU;
  OffoccModel model(c, m);
  model->to(device);
  model->eval();
  torch::NoGradGuard no_grad;
  const auto frame = [&] {
    return FrameTensors{(torch::rand({1, 4, 100, 100, 40}) < 0.05).to(torch::kFloat).to(device),
                        torch::randn({1, 3, c.image_height, c.image_width}).to(device),
                        torch::randint(-1, c.volume_voxels(), {1, c.depth_bins() * c.feature_height() * c.feature_width()},
                                       torch::kLong).to(device)};
  };
  ModelInput input{frame(), {}, {}};
  for (int f = 0; f < c.temporal_frames; ++f) {
    input.previous.push_back(frame());
    input.warp.push_back(torch::arange(c.volume_voxels(), torch::kLong).unsqueeze(0).to(device));
  }
  model->forward(input);  // warm-up
  const int runs = name == "paper" ? 2 : 5;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < runs; ++r) model->forward(input).logits.argmax(1).cpu();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / runs;
  size_t parameters = 0;
  for (const auto& p : model->parameters()) parameters += static_cast<size_t>(p.numel());
  std::printf("%s %s on %s (%d threads): %.0f ms per scan, peak RSS %.2f GB, %.2f M parameters\n", name.c_str(), modality.c_str(),
              device.is_cuda() ? "CUDA" : "CPU", torch::get_num_threads(), ms, peak_rss_gb(), parameters / 1e6);
  return 0;
}
