// The Python package's native part, `vservo._vservo`: the loader and one run, as the CLI does
// them, with no file written. python/vservo/__init__.py turns its plain results into pandas.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"
#include "io/scenario.hpp"
#include "io/sidecar.hpp"
#include "io/version.hpp"
#include "sim/simulation.hpp"

namespace py = pybind11;

namespace {

// A loaded scenario: immutable, shared by the runs made of it (in any thread).
struct PyScenario {
  std::shared_ptr<const vservo::Scenario> sc;
};

// The trace as one array (rows x columns) with the CLI's columns and log_every, and the
// sidecar's metrics block as JSON text. The GIL is released while the engine runs.
py::dict run(const PyScenario& s) {
  const vservo::Scenario& sc = *s.sc;
  const std::vector<vservo::Column> cols = vservo::trace_columns(sc);
  std::vector<double> data;
  vservo::RunResult r;
  {
    py::gil_scoped_release free;
    const long rows = vservo::step_count(sc.model) / sc.output.log_every + 1;
    data.reserve(static_cast<std::size_t>(rows) * cols.size());
    r = vservo::run(sc.model, sc.output.log_every, [&](const vservo::State& st) {
      for (const vservo::Column& c : cols) data.push_back(c.get(st, c.joint));
    });
  }
  const auto n = static_cast<py::ssize_t>(cols.size());
  const py::ssize_t rows = n ? static_cast<py::ssize_t>(data.size()) / n : 0;
  py::array_t<double> trace({rows, n});
  std::copy(data.begin(), data.end(), trace.mutable_data());
  py::list names, units, what;
  for (const vservo::Column& c : cols) {
    names.append(c.name);
    units.append(c.unit);
    what.append(c.what);
  }
  py::dict out;
  out["data"] = trace;
  out["columns"] = names;
  out["units"] = units;
  out["descriptions"] = what;
  out["metrics_json"] = vservo::metrics_json(r, &sc.model.skill, &sc.model.grasp).dump();
  out["message"] = r.message;
  return out;
}

}  // namespace

PYBIND11_MODULE(_vservo, m) {
  m.doc() = "vservo-sim's engine: load a scenario, run it (python/vservo wraps these)";
  m.attr("__version__") = vservo::kVersion;
  m.attr("__commit__") = vservo::git_commit();  // as `vservo-sim --version` and the sidecar give it
  py::class_<PyScenario>(m, "Scenario")
      .def_property_readonly("name", [](const PyScenario& s) { return s.sc->model.name; })
      .def_property_readonly("source", [](const PyScenario& s) { return s.sc->source; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.sc->model.seed; })
      .def_property_readonly("dof", [](const PyScenario& s) { return s.sc->model.dof(); })
      .def_property_readonly("log_every", [](const PyScenario& s) { return s.sc->output.log_every; })
      .def_property_readonly("resolved_json", [](const PyScenario& s) { return s.sc->resolved.dump(); })
      .def("__repr__", [](const PyScenario& s) {
        return "<vservo.Scenario '" + s.sc->model.name + "' from " + s.sc->source + ">";
      });
  // A bad input: the loader's one line ("FILE:LINE: KEY: message"); python/vservo splits it.
  py::register_exception<vservo::cfg::ConfigError>(m, "ConfigError", PyExc_ValueError);
  // (path, ["key.path=value", ...]) => Scenario
  m.def("load_scenario", [](const std::string& path, const std::vector<std::string>& sets) {
    return PyScenario{std::make_shared<const vservo::Scenario>(vservo::load_scenario(path, sets))};
  }, py::arg("path"), py::arg("sets") = std::vector<std::string>{});
  m.def("run", &run, py::arg("scenario"));
}
