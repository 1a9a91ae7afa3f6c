// wildocc.evaluate: `wildocc eval` on two folders, or on numpy arrays.
#include <pybind11/stl.h>

#include "app/python/bindings.h"
#include "core/common/progress.h"
#include "core/metrics/evaluate.h"
#include "core/ontology/ontology.h"

namespace wildocc::python {
namespace fs = std::filesystem;

namespace {
bool is_path(const py::handle& o) {
  return py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__");
}

py::object parse_json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// A single (X, Y, Z) array, or a list of them.
std::vector<py::array> array_list(const py::object& o) {
  if (py::isinstance<py::array>(o) && py::cast<py::array>(o).ndim() == 3) return {py::cast<py::array>(o)};
  std::vector<py::array> out;
  for (const py::handle& item : o) out.push_back(py::cast<py::array>(item));
  return out;
}

// --mask "all", a comma list, "none" or one mask's name, as the CLI reads it.
void set_mask_choice(EvalOptions& options, const std::string& mask) {
  if (mask == "all" || mask.find(',') != std::string::npos || mask == "none") options.variants = parse_eval_variants(mask);
  else options.mask = mask;
}

py::object evaluate_folders_py(const fs::path& truth, const fs::path& pred, const py::object& mask, const py::object& variants,
                               bool rayiou, const py::object& sequence, const py::object& grid) {
  EvalOptions options;
  if (!mask.is_none()) set_mask_choice(options, py::str(mask));
  if (!variants.is_none()) options.variants = parse_eval_variants(py::str(variants));
  options.rayiou = rayiou;
  if (!sequence.is_none()) options.sequence = fs::path(std::string(py::str(sequence)));
  if (!grid.is_none()) options.grid = grid_argument(grid, {});
  std::string json;
  {
    py::gil_scoped_release free;
    SilentProgress progress;
    const Ontology& ontology = Ontology::default_ontology();
    json = dataset_eval_json(evaluate_dataset(truth, pred, options, ontology, progress), ontology);
  }
  return parse_json(json);
}

py::object evaluate_arrays(const py::object& truth, const py::object& pred, const py::object& mask,
                           const py::object& variants, const py::object& truth_masks, bool rayiou, const py::object& grid) {
  const GridSpec spec = grid_argument(grid, {});
  const std::vector<py::array> t = array_list(truth), p = array_list(pred);
  std::vector<OccupancyGrid> truths, preds;
  for (const py::array& a : t) truths.push_back(grid_from_array(a, spec, "evaluate truth"));
  for (const py::array& a : p) preds.push_back(grid_from_array(a, spec, "evaluate pred"));
  EvalOptions options;
  // Named masks per truth grid ({"mask_lidar": m, ...}, one dict or one per grid).
  if (!truth_masks.is_none()) {
    const bool one = py::isinstance<py::dict>(truth_masks);
    std::vector<py::dict> dicts;
    if (one) dicts.assign(truths.size(), truth_masks.cast<py::dict>());
    else for (const py::handle& d : truth_masks) dicts.push_back(d.cast<py::dict>());
    if (dicts.size() != truths.size()) throw py::value_error("evaluate: truth_masks: one dict, or one per truth grid");
    for (size_t n = 0; n < truths.size(); ++n)
      for (const auto& [name, m] : dicts[n])
        truths[n].set_mask(py::str(name), grid_from_array(m.cast<py::array>(), spec, "evaluate truth_masks").labels());
  }
  if (!mask.is_none() && !py::isinstance<py::str>(mask)) {  // the mask itself, one array or one per grid
    const std::vector<py::array> masks = array_list(mask);
    if (masks.size() != truths.size() && masks.size() != 1) throw py::value_error("evaluate: mask: one array, or one per grid");
    for (size_t n = 0; n < truths.size(); ++n)
      truths[n].set_mask("mask", grid_from_array(masks[masks.size() == 1 ? 0 : n], spec, "evaluate mask").labels());
    options.mask = "mask";
  } else if (!mask.is_none()) {
    set_mask_choice(options, py::str(mask));
  }
  if (!variants.is_none()) options.variants = parse_eval_variants(py::str(variants));
  options.rayiou = rayiou;
  std::string json;
  {
    py::gil_scoped_release free;
    const Ontology& ontology = Ontology::default_ontology();
    json = eval_json(evaluate_grids(truths, preds, options, spec, ontology), ontology);
  }
  return parse_json(json);
}

py::object evaluate(const py::object& truth, const py::object& pred, const py::object& mask, const py::object& variants,
                    const py::object& truth_masks, bool rayiou, const py::object& sequence, const py::object& grid) {
  if (is_path(truth) != is_path(pred)) throw py::type_error("evaluate: give two folders, or two arrays (or lists of arrays)");
  if (is_path(truth)) {
    if (!truth_masks.is_none()) throw py::type_error("evaluate: truth_masks goes with arrays; folders carry their masks");
    const auto path = [](const py::object& o) { return fs::path(std::string(py::str(py::module_::import("os").attr("fspath")(o)))); };
    return evaluate_folders_py(path(truth), path(pred), mask, variants, rayiou, sequence, grid);
  }
  if (!sequence.is_none()) throw py::type_error("evaluate: sequence (RayIoU's origins) goes with folders");
  return evaluate_arrays(truth, pred, mask, variants, truth_masks, rayiou, grid);
}
}  // namespace

void bind_eval(py::module_& m) {
  m.def("evaluate", &evaluate, py::arg("truth"), py::arg("pred"), py::arg("mask") = py::none(),
        py::arg("variants") = py::none(), py::arg("truth_masks") = py::none(), py::arg("rayiou") = false,
        py::arg("sequence") = py::none(), py::arg("grid") = py::none(),
        R"(Score predictions against a truth: the numbers and keys of `wildocc eval --json`.

truth, pred: two folders (paired by file stem, in any format eval reads, or two dataset
             folders paired by sequence), or two (X, Y, Z) uint8 arrays, or two lists of them.
mask:        a truth mask's name (mask_lidar, mask_camera), "all", a comma list, "none";
             with arrays, also the mask itself (an array, or one per grid: 1 = scored).
variants:    "all" or a comma list (none, lidar, camera, lidar_and_camera): each in one pass.
truth_masks: with arrays, the truth's named masks: a dict {name: array}, or one per grid.
rayiou:      also RayIoU (with arrays, from each grid's own sensor origin).
sequence:    with folders, the sequence whose poses place RayIoU's origins.
grid:        None (each folder's grid.yaml, else the paper's), a preset name, or a grid.yaml.
Returns a dict as eval's JSON: {"scans", "voxels", "geometry_iou", "miou", "class_iou", "confusion", ...}.)");
}

}  // namespace wildocc::python
