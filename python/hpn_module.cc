// The Python module `hpn` (its compiled part, hpn._hpn): datasets, models and scoring
// as numpy arrays, and the hpn tool's commands in process. Each binding file binds one part (bindings/).
//
// Errors: hpn::DatasetError becomes hpn.DatasetError (a ValueError) with the message
// the CLI prints after its "hpn <command>: error:" prefix; hpn's argument errors
// (std::invalid_argument, std::domain_error) become ValueError.
#include <pybind11/pybind11.h>

#include "bindings/py_support.h"
#include "hpn/error.h"

PYBIND11_MODULE(_hpn, m) {
  m.doc() = "hpn's compiled core: datasets, models, scoring (see the package hpn).";
  pybind11::register_exception<hpn::DatasetError>(m, "DatasetError", PyExc_ValueError);
  hpn::python::BindDatasets(m);
  hpn::python::BindModels(m);
  hpn::python::BindScoring(m);
  hpn::python::BindCommands(m);
}
