// The extension module wildocc._wildocc; python/wildocc/__init__.py re-exports it.
#include "app/python/bindings.h"

PYBIND11_MODULE(_wildocc, m) {
  m.doc() = "WildOcc Studio's engine: occupancy grids, sequences, evaluation, ground truth (docs/python.md).";
  using namespace wildocc::python;
  bind_errors(m);
  bind_grids(m);
  bind_sequence(m);
  bind_eval(m);
  bind_generate(m);
  bind_dataset(m);
}
