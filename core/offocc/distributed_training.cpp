#include "core/offocc/distributed_training.h"

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <glog/logging.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "core/common/error.h"
#include "core/common/fnv1a.h"

namespace wildocc {

struct TrainingGroup::Impl {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

namespace {
std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

bool is_loopback(const std::string& host) { return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1"; }

// The interface Gloo talks on: GLOO_SOCKET_IFNAME when set, loopback for a
// one-host run, else the address this host's name resolves to.
std::shared_ptr<::gloo::transport::Device> gloo_device(const DistributedSetup& s) {
  if (const char* interface = std::getenv("GLOO_SOCKET_IFNAME"); interface && *interface)
    return c10d::ProcessGroupGloo::createDeviceForInterface(interface);
  if (is_loopback(s.master_addr)) return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  return c10d::ProcessGroupGloo::createDefaultDevice();
}

// Every rank counts itself in, then waits (up to the setup's timeout) until
// all have: Gloo's own rendezvous would wait for its collective timeout.
void wait_for_every_rank(c10d::Store& store, const DistributedSetup& s, const std::string& who) {
  const std::string key = "wildocc/ranks_joined";
  int64_t joined = store.add(key, 1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(s.timeout_s * 1000));
  while (joined < s.world) {
    if (std::chrono::steady_clock::now() > deadline)
      throw Error(who + ": " + std::to_string(joined) + " of " + std::to_string(s.world) + " ranks arrived at " + s.master_addr + ":" +
                  std::to_string(s.master_port) + " within " + std::to_string(static_cast<int>(s.timeout_s)) +
                  " s (WORLD_SIZE, WILDOCC_DIST_TIMEOUT)");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    joined = store.add(key, 0);
  }
}

torch::Tensor flat_gradients(const std::vector<torch::Tensor>& parameters, bool contributed) {
  std::vector<torch::Tensor> pieces;
  pieces.reserve(parameters.size() + 1);
  for (const auto& p : parameters) {
    const auto& g = p.grad();
    pieces.push_back(g.defined() && contributed ? g.detach().reshape(-1).to(torch::kFloat32).cpu()
                                                : torch::zeros({p.numel()}, torch::kFloat32));
  }
  pieces.push_back(torch::full({1}, contributed ? 1.0f : 0.0f));  // how many ranks had data
  return torch::cat(pieces);
}
}  // namespace

TrainingGroup::TrainingGroup(const DistributedSetup& s) : setup_(s), impl_(std::make_unique<Impl>()) {
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(s.timeout_s * 1000));
  const std::string where = s.master_addr + ":" + std::to_string(s.master_port);
  const std::string who = "rank " + std::to_string(s.rank) + " of " + std::to_string(s.world);
  // c10d logs each failed connect through glog before it throws; our error says it once.
  const int log_level = FLAGS_minloglevel;
  FLAGS_minloglevel = google::GLOG_FATAL;
  struct RestoreLogLevel {
    int level;
    ~RestoreLogLevel() { FLAGS_minloglevel = level; }
  } restore{log_level};
  try {
    c10d::TCPStoreOptions options;
    options.port = static_cast<std::uint16_t>(s.master_port);
    options.isServer = s.rank == 0;
    options.numWorkers = static_cast<size_t>(s.world);
    options.waitWorkers = false;  // measured: 1.13's server waited on past its timeout; wait_for_every_rank does it
    options.timeout = timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(s.master_addr, options);
  } catch (const std::exception& e) {
    throw Error(who + ": " + (s.rank == 0 ? "could not serve the rendezvous at " : "could not reach the master at ") + where +
                " within " + std::to_string(static_cast<int>(s.timeout_s)) + " s (MASTER_ADDR, MASTER_PORT, WILDOCC_DIST_TIMEOUT): " +
                first_line(e.what()));
  }
  wait_for_every_rank(*impl_->store, s, who);
  try {
    auto options = c10d::ProcessGroupGloo::Options::create();
    options->timeout = std::max(timeout, std::chrono::milliseconds(30 * 60 * 1000));  // a step may wait for rank 0's validation
    options->devices.push_back(gloo_device(s));
    impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, s.rank, s.world, options);
  } catch (const std::exception& e) {
    throw Error(who + ": could not join the Gloo group through " + where + ": " + first_line(e.what()));
  }
}

TrainingGroup::~TrainingGroup() = default;

void TrainingGroup::broadcast(const std::vector<torch::Tensor>& tensors) {
  torch::NoGradGuard no_grad;
  for (const auto& t : tensors) {
    std::vector<at::Tensor> one{t.detach().contiguous().cpu()};
    impl_->group->broadcast(one)->wait();
    t.detach().copy_(one.front());
  }
}

void TrainingGroup::average_gradients(const std::vector<torch::Tensor>& parameters, bool contributed) {
  torch::NoGradGuard no_grad;
  std::vector<at::Tensor> flat{flat_gradients(parameters, contributed)};
  impl_->group->allreduce(flat)->wait();
  const float ranks_with_data = flat.front()[-1].item<float>();
  const auto mean = flat.front() / std::max(1.0f, ranks_with_data);
  int64_t at = 0;
  for (const auto& p : parameters) {
    const auto piece = mean.slice(0, at, at + p.numel()).view(p.sizes()).to(p.options());
    at += p.numel();
    if (p.grad().defined())
      p.mutable_grad().copy_(piece);
    else
      p.mutable_grad() = piece.clone();
  }
}

void TrainingGroup::sum(std::vector<double>& values) {
  std::vector<at::Tensor> t{torch::tensor(values, torch::kFloat64)};
  impl_->group->allreduce(t)->wait();
  for (size_t i = 0; i < values.size(); ++i) values[i] = t.front()[static_cast<int64_t>(i)].item<double>();
}

uint64_t parameter_checksum(const std::vector<torch::Tensor>& parameters) {
  uint64_t hash = fnv1a(nullptr, 0);  // the offset basis
  for (const auto& p : parameters) {
    const auto bytes = p.detach().contiguous().cpu();
    hash = fnv1a(bytes.data_ptr(), static_cast<size_t>(bytes.numel()) * bytes.element_size(), hash);
  }
  return hash;
}

}  // namespace wildocc
