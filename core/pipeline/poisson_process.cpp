#include "core/pipeline/poisson_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "core/common/error.h"
#include "core/pipeline/reconstruct.h"

namespace wildocc {
namespace {

using Clock = std::chrono::steady_clock;

// Open3D's PoissonRecon writes diagnostics ("Extract bad average roots: 4")
// straight to stdout, where they break the CLI's tables. Nothing else of ours
// writes to stdout while Poisson runs, so its stdout goes to /dev/null then.
class QuietStdout {
 public:
  QuietStdout() {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStdout() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_ = -1;
};

PoissonSolve solve(const open3d::geometry::PointCloud& cloud, int depth) {
  const auto t = Clock::now();
  auto [mesh, densities] = open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson(
      cloud, static_cast<size_t>(depth), 0, kPoissonScale, /*linear_fit=*/false, /*n_threads=*/1);
  PoissonSolve out{std::move(mesh), std::move(densities), 0};
  out.seconds = std::chrono::duration<double>(Clock::now() - t).count();
  return out;
}

bool write_all(int fd, const void* data, size_t bytes) {
  const auto* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::write(fd, p, bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<size_t>(n);
  }
  return true;
}

bool read_all(int fd, void* data, size_t bytes) {
  auto* p = static_cast<char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::read(fd, p, bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<size_t>(n);
  }
  return true;
}

// The child's message: a status byte, then either the seconds, the three
// counts and the arrays, or an error's length and text.
[[noreturn]] void run_child(int fd, const open3d::geometry::PointCloud& cloud, int depth) {
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDOUT_FILENO);
  try {
    const PoissonSolve s = solve(cloud, depth);
    const uint8_t ok = 1;
    const uint64_t counts[3] = {s.mesh->vertices_.size(), s.mesh->triangles_.size(), s.densities.size()};
    const bool sent = write_all(fd, &ok, 1) && write_all(fd, &s.seconds, sizeof s.seconds) && write_all(fd, counts, sizeof counts) &&
                      write_all(fd, s.mesh->vertices_.data(), counts[0] * sizeof(Eigen::Vector3d)) &&
                      write_all(fd, s.mesh->triangles_.data(), counts[1] * sizeof(Eigen::Vector3i)) &&
                      write_all(fd, s.densities.data(), counts[2] * sizeof(double));
    ::_exit(sent ? 0 : 3);
  } catch (const std::exception& e) {
    const uint8_t failed = 0;
    const uint32_t length = static_cast<uint32_t>(std::strlen(e.what()));
    static_cast<void>(write_all(fd, &failed, 1) && write_all(fd, &length, sizeof length) && write_all(fd, e.what(), length));
    ::_exit(1);
  } catch (...) {
    ::_exit(2);
  }
}

}  // namespace

PoissonSolve solve_poisson(const open3d::geometry::PointCloud& cloud, int depth) {
  const QuietStdout quiet;
  return solve(cloud, depth);
}

PoissonChild::PoissonChild(const open3d::geometry::PointCloud& cloud, int depth, std::string what) : what_(std::move(what)) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(what_ + ": no pipe for the Poisson child process: " + std::strerror(errno));
  std::fflush(nullptr);  // nothing buffered is written twice
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(what_ + ": cannot start the Poisson child process: " + std::strerror(error));
  }
  if (pid_ == 0) {
    // The child dies with this process: it holds copies of this process's
    // descriptors (the output folder's lock among them), which a killed run
    // must not leave held while an orphan finishes its solve.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(4);  // the parent died before prctl
    ::close(fds[0]);
    run_child(fds[1], cloud, depth);
  }
  ::close(fds[1]);
  fd_ = fds[0];
}

PoissonChild::~PoissonChild() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

PoissonSolve PoissonChild::collect() {
  PoissonSolve out;
  out.mesh = std::make_shared<open3d::geometry::TriangleMesh>();
  uint8_t ok = 0;
  uint64_t counts[3] = {0, 0, 0};
  std::string failure;
  bool received = read_all(fd_, &ok, 1);
  if (received && ok == 1) {
    received = read_all(fd_, &out.seconds, sizeof out.seconds) && read_all(fd_, counts, sizeof counts);
    if (received) {
      out.mesh->vertices_.resize(counts[0]);
      out.mesh->triangles_.resize(counts[1]);
      out.densities.resize(counts[2]);
      received = read_all(fd_, out.mesh->vertices_.data(), counts[0] * sizeof(Eigen::Vector3d)) &&
                 read_all(fd_, out.mesh->triangles_.data(), counts[1] * sizeof(Eigen::Vector3i)) &&
                 read_all(fd_, out.densities.data(), counts[2] * sizeof(double));
    }
  } else if (received) {
    uint32_t length = 0;
    if (read_all(fd_, &length, sizeof length) && length < 65536) {
      failure.resize(length);
      read_all(fd_, failure.data(), length);
    }
  }
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (received && ok == 1 && WIFEXITED(status) && WEXITSTATUS(status) == 0) return out;
  if (!failure.empty()) throw Error(what_ + ": Poisson failed: " + failure);
  if (WIFSIGNALED(status))
    throw Error(what_ + ": the Poisson child process was killed by signal " + std::to_string(WTERMSIG(status)) +
                " (out of memory?)");
  throw Error(what_ + ": the Poisson child process ended without a mesh (exit status " +
              std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

}  // namespace wildocc
