// sbs._core: the C++ half of the Python module (python/sbs/__init__.py is the API users call).
#include <exception>

#include "core.hpp"
#include "lab/batch_stop.hpp"
#include "lang/output_file.hpp"

namespace {
namespace py = pybind11;

// The failures as python/sbs/errors.py's classes, built there (they parse the texts).
void set_python_error(const char* factory, const std::string& text, const std::string& json = "") {
  auto errors = py::module_::import("sbs.errors");
  py::object e = json.empty() ? errors.attr(factory)(text) : errors.attr(factory)(text, json);
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(e.ptr())), e.ptr());
}
}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "sbs's C++ libraries; use the package sbs";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sbs::py::rule_failure& e) {
      set_python_error("_rule_error", e.what(), e.json);
    } catch (const sbs::py::scenario_failure& e) {
      set_python_error("_scenario_error", e.what());
    } catch (const sbs::sim::scenario_error& e) {
      set_python_error("_scenario_error", e.what());
    } catch (const sbs::output_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  sbs::py::register_diagnostics(m);
  sbs::py::register_rules(m);
  sbs::py::register_run(m);
  sbs::py::register_batch(m);
}
