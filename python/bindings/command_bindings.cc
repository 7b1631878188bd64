// The Python binding of the hpn tool's commands: hpn.run("intervene", data=..., ...)
// runs `hpn intervene --data ...` in this process (the tool's own code, options and
// checks), so every study and readout the CLI has is callable from Python. The
// package's wrapper (python/hpn/commands.py) turns keyword arguments into flags and
// reads the report back.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "commands.h"
#include "hpn/argument_error.h"
#include "py_support.h"

namespace hpn::python {

void BindCommands(py::module_& m) {
  // A bad command line is a ValueError with the CLI's message, less its prefix.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const cli::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, (e.message + " (see 'hpn " + e.command + " --help')").c_str());
    }
  });
  m.def("_run", [](const std::string& name, const std::vector<std::string>& args) {
          py::gil_scoped_release release;
          return cli::RunCommand(name, args);
        },
        py::arg("name"), py::arg("args"));
}

}  // namespace hpn::python
