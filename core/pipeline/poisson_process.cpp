#include "core/pipeline/poisson_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <numeric>
#include <system_error>
#include <thread>

#include "core/common/error.h"
#include "core/common/plugin_library.h"
#include "core/pipeline/reconstruct.h"

namespace wildocc {
namespace {

using Clock = std::chrono::steady_clock;

// clang-14's AddressSanitizer has no fork handler for its allocator (LLVM
// installs one from version 18, llvm-project pull request 75290): a child
// forked while another thread of the parent holds the allocator's lock waits
// for it forever. Seen: test_studio's Poisson child hung in asan_memalign
// under `packaging/run-asan-tests.sh all`. glibc's malloc is fork-safe, so the
// ordinary build forks; a sanitized build solves in this process, one task
// after the other, which gives the same meshes (solve_poisson_all).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kForkedChildrenAreSafe = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kForkedChildrenAreSafe = false;
#else
constexpr bool kForkedChildrenAreSafe = true;
#endif
#else
constexpr bool kForkedChildrenAreSafe = true;
#endif

// Open3D's PoissonRecon writes diagnostics straight to stdout ("Extract bad
// average roots: 4") and warnings to stderr ("[WARNING] ./PoissonRecon/Src/
// FEMTree.IsoSurface.specialized.inl (Line 1858)"), where they break the
// CLI's tables and progress bar. Both go to /dev/null while Poisson runs: an
// in-process solve runs only when nothing else of ours does (a thread budget
// of one; solve_poisson_all), and a child does nothing else.
class QuietOutput {
 public:
  QuietOutput() {
    std::fflush(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    for (int n = 0; n < 2; ++n) {
      saved_[n] = ::dup(kStreams[n]);
      if (saved_[n] >= 0 && null >= 0) ::dup2(null, kStreams[n]);
    }
    if (null >= 0) ::close(null);
  }
  ~QuietOutput() {
    std::fflush(nullptr);
    for (int n = 0; n < 2; ++n)
      if (saved_[n] >= 0) {
        ::dup2(saved_[n], kStreams[n]);
        ::close(saved_[n]);
      }
  }
  QuietOutput(const QuietOutput&) = delete;
  QuietOutput& operator=(const QuietOutput&) = delete;

 private:
  static constexpr int kStreams[2] = {STDOUT_FILENO, STDERR_FILENO};
  int saved_[2] = {-1, -1};
};

// One thread: with Open3D's default (every core) the mesh changes from run to
// run (6 of 30 grids of a 30-scan window differed; one thread: 0), and it was
// 2x slower with the other core busy. Quiet 2-core VM, same window: ground
// 1.8-2.1 s vs 1.5-1.7 s, non-ground 5.5-5.7 s vs 5.2-5.3 s.
PoissonSolve solve(const OrientedPoints& cloud, int depth, PoissonEntry entry) {
  const auto t = Clock::now();
  PoissonSolve out;
  entry(cloud, depth, kPoissonScale, out.mesh, out.densities);
  out.seconds = std::chrono::duration<double>(Clock::now() - t).count();
  return out;
}

// Open3D, and the 17 VTK libraries it links, are mapped at the first solve,
// not when the program starts: `wildocc eval` and `import wildocc` never
// reconstruct (issue 40). In the parent, before any child is forked, so each
// child has it already.
PoissonEntry poisson_entry() {
  static const PoissonEntry entry = reinterpret_cast<PoissonEntry>(plugin_symbol(kPoissonPlugin, kPoissonEntry, "wildocc"));
  return entry;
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
[[noreturn]] void run_child(int fd, const OrientedPoints& cloud, int depth, PoissonEntry entry) {
  // Poisson's chatter and warnings (QuietOutput); a failure comes back down
  // the pipe or as the signal that ended the child.
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
  }
  try {
    const PoissonSolve s = solve(cloud, depth, entry);
    const uint8_t ok = 1;
    const uint64_t counts[3] = {s.mesh.vertices.size(), s.mesh.triangles.size(), s.densities.size()};
    const bool sent = write_all(fd, &ok, 1) && write_all(fd, &s.seconds, sizeof s.seconds) && write_all(fd, counts, sizeof counts) &&
                      write_all(fd, s.mesh.vertices.data(), counts[0] * sizeof(Eigen::Vector3d)) &&
                      write_all(fd, s.mesh.triangles.data(), counts[1] * sizeof(Eigen::Vector3i)) &&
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

PoissonSolve solve_poisson(const OrientedPoints& cloud, int depth) {
  const PoissonEntry entry = poisson_entry();
  const QuietOutput quiet;
  return solve(cloud, depth, entry);
}

// Children are started one at a time: a child forked while another's pipe is
// still open at both ends here would hold that pipe's write end, and this
// process would wait for the second child's exit to see the first one's death.
std::mutex starting_children;

PoissonChild::PoissonChild(const OrientedPoints& cloud, int depth, std::string what) : what_(std::move(what)) {
  const PoissonEntry entry = poisson_entry();  // here, so that a missing plugin is this process's error
  const std::lock_guard<std::mutex> one_at_a_time(starting_children);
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
    run_child(fds[1], cloud, depth, entry);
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
  uint8_t ok = 0;
  uint64_t counts[3] = {0, 0, 0};
  std::string failure;
  bool received = read_all(fd_, &ok, 1);
  if (received && ok == 1) {
    received = read_all(fd_, &out.seconds, sizeof out.seconds) && read_all(fd_, counts, sizeof counts);
    if (received) {
      out.mesh.vertices.resize(counts[0]);
      out.mesh.triangles.resize(counts[1]);
      out.densities.resize(counts[2]);
      received = read_all(fd_, out.mesh.vertices.data(), counts[0] * sizeof(Eigen::Vector3d)) &&
                 read_all(fd_, out.mesh.triangles.data(), counts[1] * sizeof(Eigen::Vector3i)) &&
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

std::vector<PoissonSolve> solve_poisson_all(const std::vector<PoissonTask>& tasks, int processes) {
  std::vector<PoissonSolve> solved(tasks.size());
  if (processes <= 1 || !kForkedChildrenAreSafe) {
    for (size_t n = 0; n < tasks.size(); ++n) solved[n] = solve_poisson(*tasks[n].cloud, tasks[n].depth);
    return solved;
  }
  // Every solve in a child, none here, even a single one: a child forked
  // during a solve in this process would inherit PoissonRecon's global state
  // half-way through, and this process's other threads (the next window's
  // reading) keep their stderr.
  std::vector<size_t> order(tasks.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return tasks[a].cost > tasks[b].cost; });
  std::vector<std::exception_ptr> failed(tasks.size());
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t k = next++; k < order.size(); k = next++) {
      const PoissonTask& task = tasks[order[k]];
      try {
        PoissonChild child(*task.cloud, task.depth, task.what);
        solved[order[k]] = child.collect();
      } catch (...) {
        failed[order[k]] = std::current_exception();
      }
    }
  };
  // Threads that only wait on their children (this one among them); the
  // children do the work. A thread that cannot be started leaves its share
  // to the others.
  std::vector<std::thread> waiters;
  const size_t count = std::min(tasks.size(), static_cast<size_t>(processes));
  for (size_t w = 1; w < count; ++w) {
    try {
      waiters.emplace_back(work);
    } catch (const std::system_error&) {
      break;
    }
  }
  work();
  for (auto& w : waiters) w.join();
  for (const auto& f : failed)
    if (f) std::rethrow_exception(f);
  return solved;
}

}  // namespace wildocc
