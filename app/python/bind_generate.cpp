// wildocc.generate (the pipeline, as `wildocc generate`) and wildocc.vote.
#include <pybind11/stl.h>

#include <atomic>
#include <thread>

#include "app/python/bindings.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"
#include "core/pipeline/generate.h"
#include "core/pipeline/generate_dataset.h"
#include "core/pipeline/gt_config.h"
#include "core/pipeline/vote.h"
#include "core/rellis/dataset.h"
#include "core/rellis/sequence.h"

namespace wildocc::python {
namespace fs = std::filesystem;

namespace {
// Progress into a Python callback(label, done, total); Ctrl+C (a pending
// KeyboardInterrupt) cancels the run, which stops as `wildocc generate`
// stops on Ctrl+C: between work items, nothing half-written.
class PythonProgress final : public Progress {
 public:
  explicit PythonProgress(py::object callback) : callback_(std::move(callback)), main_(std::this_thread::get_id()) {}
  void begin(const std::string& label, size_t total) override {
    label_ = label, total_ = total;
    report(0);
  }
  void advance(size_t done) override { report(done); }
  void end() override {}
  bool cancelled() const override {
    if (cancelled_) return true;
    if (std::this_thread::get_id() != main_) return false;  // signals reach Python's main thread only
    py::gil_scoped_acquire held;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();  // raised again as KeyboardInterrupt when Cancelled leaves the call
      cancelled_ = true;
    }
    return cancelled_;
  }

 private:
  void report(size_t done) {
    if (callback_.is_none()) return;
    py::gil_scoped_acquire held;
    try {
      callback_(label_, done, total_);
    } catch (py::error_already_set& e) {  // a callback that raises cancels, as Ctrl+C does
      if (!e.matches(PyExc_KeyboardInterrupt)) e.discard_as_unraisable("wildocc.generate progress callback");
      cancelled_ = true;
    }
  }
  py::object callback_;
  std::thread::id main_;
  std::string label_;
  size_t total_ = 0;
  mutable std::atomic<bool> cancelled_ = false;
};

py::dict window_dict(const WindowReport& w) {
  py::dict d;
  d["first"] = w.first, d["last"] = w.last;
  d["raw_points"] = w.raw_points, d["points"] = w.points;
  d["ground_points"] = w.ground_points, d["non_ground_points"] = w.non_ground_points;
  d["faces"] = w.faces, d["scans_written"] = w.scans_written;
  d["seconds"] = w.seconds;
  d["voxels_by_class"] = w.voxels_by_class;
  d["masks"] = w.masks;
  d["peak_rss_gb"] = w.peak_rss_gb;
  return d;
}

py::dict report_dict(const GenerateReport& r) {
  py::dict d;
  py::list windows;
  for (const WindowReport& w : r.windows) windows.append(window_dict(w));
  d["windows"] = windows;
  d["scans_written"] = r.scans_written, d["scans_skipped"] = r.scans_skipped;
  d["scans_kept_edited"] = r.scans_kept_edited;
  d["scans_rewritten_other_config"] = r.scans_rewritten_other_config;
  d["seconds"] = r.seconds;
  d["voxels_voted"] = r.voxels_voted;
  return d;
}

py::dict generate(const std::string& input, const fs::path& out, const py::object& config, const py::object& progress,
                  bool no_overwrite, const py::kwargs& settings) {
  GtConfig c = config.is_none() ? GtConfig{} : GtConfig::from_yaml_file(std::string(py::str(config)));
  if (settings.size() > 0) c = c.with_settings(py::str(py::module_::import("json").attr("dumps")(settings)));
  const DatasetSelection d = select_dataset(input);
  const Ontology& ontology = Ontology::default_ontology();
  const OnConfigChange on_change = no_overwrite ? OnConfigChange::Refuse : OnConfigChange::Rewrite;
  PythonProgress report(progress);
  if (d.whole_root) {
    DatasetGenerateReport r;
    {
      py::gil_scoped_release free;
      r = generate_dataset(d, out, c, ontology, report, on_change);
    }
    py::dict all, sequences;
    for (const auto& s : r.sequences) sequences[py::str(s.name)] = report_dict(s.report);
    all["sequences"] = sequences;
    all["seconds"] = r.seconds;
    return all;
  }
  GenerateReport r;
  {
    py::gil_scoped_release free;
    const Sequence seq = d.open(0, ontology);
    d.scans_of(0, seq);  // a split naming a frame the sequence lacks is an error before any work
    r = generate_ground_truth(seq, out, c, report, std::nullopt, d.sequences[0].frames, on_change);
  }
  return report_dict(r);
}

// The vote of core/pipeline/vote.h on arrays: points (N, 3) in the grid's
// (ego) frame, labels (N,) raw RELLIS-3D ids, the occupied voxels' linear indices.
py::array_t<uint8_t> vote(const py::array_t<float, py::array::c_style | py::array::forcecast>& points,
                          const py::array_t<uint16_t, py::array::c_style | py::array::forcecast>& labels,
                          const py::array_t<int64_t, py::array::c_style | py::array::forcecast>& occupied_indices,
                          const py::object& grid, int k, const std::string& mode) {
  const GridSpec spec = grid_argument(grid, {});
  if (points.ndim() != 2 || (points.shape(1) != 3 && points.shape(1) != 4))
    throw py::value_error("vote: points of shape (N, 3) (or (N, 4): the 4th column is ignored)");
  if (labels.ndim() != 1 || labels.shape(0) != points.shape(0)) throw py::value_error("vote: one label per point");
  if (k < 1 || k > 1000) throw py::value_error("vote: k must be 1-1000");
  AggregatedCloud cloud;
  const auto n = static_cast<size_t>(points.shape(0));
  const auto columns = static_cast<size_t>(points.shape(1));
  cloud.points.resize(n);
  for (size_t p = 0; p < n; ++p)
    cloud.points[p] = Eigen::Vector3f(points.data()[p * columns], points.data()[p * columns + 1], points.data()[p * columns + 2]);
  cloud.labels.assign(labels.data(), labels.data() + n);
  std::vector<uint8_t> occupied(spec.voxel_count(), 0);
  for (py::ssize_t i = 0; i < occupied_indices.size(); ++i) {
    const int64_t v = occupied_indices.data()[i];
    if (v < 0 || static_cast<size_t>(v) >= occupied.size()) throw py::value_error("vote: a voxel index outside the grid");
    occupied[static_cast<size_t>(v)] = 1;
  }
  std::vector<uint8_t> out(spec.voxel_count(), 0);
  {
    py::gil_scoped_release free;
    const LabelledPoints labelled(cloud, Ontology::default_ontology());
    const VoteResult r = vote_labels(labelled, occupied, Eigen::Isometry3d::Identity(), spec, parse_vote(mode), k);
    for (size_t n = 0; n < r.voxels.size(); ++n) out[r.voxels[n]] = r.labels[n];
  }
  return to_numpy(std::move(out), {spec.dims[0], spec.dims[1], spec.dims[2]});
}
}  // namespace

void bind_generate(py::module_& m) {
  m.def("generate", &generate, py::arg("sequence"), py::arg("out"), py::arg("config") = py::none(),
        py::arg("progress") = py::none(), py::arg("no_overwrite") = false,
        R"(Generate ground truth, as `wildocc generate SEQUENCE --out OUT` does (the same files, byte for byte).

sequence: a sequence folder, or a dataset root with @split.
config:   a config YAML (resources/configs/generate.yaml lists the keys); **settings override
          its keys one by one, e.g. generate(seq, out, window=20, masks=False).
progress: callable(label, done, total), called as the run goes; raising in it cancels.
The GIL is released while it runs; Ctrl+C (KeyboardInterrupt) stops it cleanly between
scans, nothing half-written, and a rerun resumes. Returns the run report as a dict.)");
  m.def("vote", &vote, py::arg("points"), py::arg("labels"), py::arg("occupied_indices"), py::arg("grid") = py::none(),
        py::arg("k") = 15, py::arg("mode") = "knn",
        R"(The pipeline's KNN vote on arrays: a (X, Y, Z) uint8 grid.

points: (N, 3) float, in the grid's frame (ego); labels: (N,) raw RELLIS-3D ids;
occupied_indices: the occupied voxels' linear indices (C order, (i*Y + j)*Z + k).
Each occupied voxel takes the majority class of its k nearest labelled points.)");
}

}  // namespace wildocc::python
