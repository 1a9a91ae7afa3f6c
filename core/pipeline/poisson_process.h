#pragma once
// Open3D's screened Poisson solve, in this process or in a child process.
// PoissonRecon keeps its state in globals, so two solves cannot run in one
// process at once; a forked child runs one beside this process's (the
// coarse ground mesh beside the fine non-ground one, reconstruct.h). Open3D
// itself is loaded only for the first solve (open3d_poisson/, below): a
// program that reconstructs nothing never maps it.
#include <sys/types.h>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace wildocc {

// Poisson's input: points with the normals it integrates (oriented).
struct OrientedPoints {
  std::vector<Eigen::Vector3d> points, normals;
};

struct PoissonMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

struct PoissonSolve {
  PoissonMesh mesh;
  std::vector<double> densities;  // per vertex
  double seconds = 0;
};

// On one thread: with Open3D's default (every core) the mesh changes from run
// to run. Poisson's chatter on stdout and stderr is silenced meanwhile.
PoissonSolve solve_poisson(const OrientedPoints& cloud, int depth);

// The entry point of the Open3D plugin (libwildocc_open3d_poisson.so): the
// solve itself, on one thread, Open3D's output as it gives it.
using PoissonEntry = void (*)(const OrientedPoints& cloud, int depth, double scale, PoissonMesh& mesh,
                              std::vector<double>& densities);
inline constexpr const char* kPoissonPlugin = "libwildocc_open3d_poisson.so";
inline constexpr const char* kPoissonEntry = "wildocc_open3d_poisson_solve";

// The same solve in a forked child process, started by the constructor; the
// child computes nothing else (no TBB, no OpenMP team of more than one
// thread), writes the mesh down a pipe and exits. The mesh is the one
// solve_poisson gives.
class PoissonChild {
 public:
  PoissonChild(const OrientedPoints& cloud, int depth, std::string what);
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
  const OrientedPoints* cloud = nullptr;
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
