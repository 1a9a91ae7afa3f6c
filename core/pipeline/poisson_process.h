#pragma once
// Open3D's screened Poisson solve, in this process or in a child process.
// PoissonRecon keeps its state in globals, so two solves cannot run in one
// process at once; a forked child runs one beside this process's (the
// coarse ground mesh beside the fine non-ground one, reconstruct.h). Internal
// to the pipeline: it includes Open3D.
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <sys/types.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace wildocc {

struct PoissonSolve {
  std::shared_ptr<open3d::geometry::TriangleMesh> mesh;  // vertices and triangles only
  std::vector<double> densities;                         // per vertex
  double seconds = 0;
};

// On one thread: with Open3D's default (every core) the mesh changes from run
// to run. Poisson's chatter on stdout and stderr is silenced meanwhile.
PoissonSolve solve_poisson(const open3d::geometry::PointCloud& cloud, int depth);

// The same solve in a forked child process, started by the constructor; the
// child computes nothing else (no TBB, no OpenMP team of more than one
// thread), writes the mesh down a pipe and exits. The mesh is the one
// solve_poisson gives.
class PoissonChild {
 public:
  PoissonChild(const open3d::geometry::PointCloud& cloud, int depth, std::string what);
  ~PoissonChild();  // a child never collected is killed and reaped
  PoissonChild(const PoissonChild&) = delete;
  PoissonChild& operator=(const PoissonChild&) = delete;
  // Waits for the child; throws Error naming `what` if it failed or died.
  PoissonSolve collect();

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string what_;
};

// One solve of solve_poisson_all.
struct PoissonTask {
  const open3d::geometry::PointCloud* cloud = nullptr;
  int depth = 8;
  std::string what;  // for errors
  double cost = 0;   // the larger start first (e.g. points); only the order of starts
};

// Every task's solve, each the mesh solve_poisson gives, in the tasks' order.
// `processes` ≤ 1: one after the other in this process; else up to
// `processes` PoissonChild processes at once (one thread each), started
// costliest first, so the result is the same whatever `processes` is (an
// AddressSanitizer build always solves here: its allocator is not fork-safe,
// poisson_process.cpp). Throws
// the error of the first failed task, in the tasks' order.
std::vector<PoissonSolve> solve_poisson_all(const std::vector<PoissonTask>& tasks, int processes);

}  // namespace wildocc
