// The Python module `hpn` (its compiled part, hpn._hpn): datasets, models and scoring
// as numpy arrays, over hpn's libraries and studies (hpn.run runs the hpn executable). Each
// binding file binds one part (bindings/).
//
// Errors: hpn::DatasetError becomes hpn.DatasetError (a ValueError) with the message
// the CLI prints after its "hpn <command>: error:" prefix; hpn's argument errors
// (std::invalid_argument, std::domain_error) become ValueError.
#include <cstdlib>
#include <memory>
#include <optional>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings/py_support.h"
#include "hpn/error.h"
#include "hpn/threads.h"

namespace {

// The module's thread cap (hpn/threads.h), replaced by set_threads.
std::unique_ptr<hpn::ThreadLimit>& ModuleThreadLimit() {
  static std::unique_ptr<hpn::ThreadLimit> limit;
  return limit;
}

void SetThreads(std::optional<int> threads) {
  const int n = threads ? *threads : hpn::DefaultThreadCount();
  ModuleThreadLimit().reset();
  ModuleThreadLimit() = std::make_unique<hpn::ThreadLimit>(n);
}

}  // namespace

PYBIND11_MODULE(_hpn, m) {
  m.doc() = "hpn's compiled core: datasets, models, scoring (see the package hpn).";
  pybind11::register_exception<hpn::DatasetError>(m, "DatasetError", PyExc_ValueError);
  hpn::python::BindDatasets(m);
  hpn::python::BindModels(m);
  hpn::python::BindScoring(m);
  m.def("set_threads", &SetThreads, pybind11::arg("threads") = pybind11::none(),
        "Caps the threads hpn uses (None: HPN_NUM_THREADS, else all cores); results do not depend on it.");
  m.def("threads", &hpn::CurrentThreadCount, "The threads hpn may use now.");
  if (std::getenv("HPN_NUM_THREADS") != nullptr) SetThreads(std::nullopt);
}
