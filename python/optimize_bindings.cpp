/// @file The design optimisation (study/optimize.hpp) in Python: the study and its [optimize]
/// table read as `flexgrip optimize` reads them (app's read_optimize_setup), every trial value
/// set in the study's TOML and read again.

#include "python/bindings.hpp"
#include "study/optimize.hpp"
#include "study/optimize_file.hpp"
#include "study/study_document.hpp"
#include "study/study_file.hpp"

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

namespace py = pybind11;

namespace flexgrip::python {

void bind_optimize(py::module_& m) {
  py::class_<study::DesignConstraint>(m, "DesignConstraint", "One constraint at one design: it holds when margin >= 0.")
      .def_readonly("name", &study::DesignConstraint::name)
      .def_readonly("unit", &study::DesignConstraint::unit, "of margin")
      .def_readonly("margin", &study::DesignConstraint::margin);
  py::class_<study::DesignPoint>(m, "DesignPoint", "A design and what the optimiser knows of it, SI unless said.")
      .def_readonly("values", &study::DesignPoint::values, "in the variables' units")
      .def_readonly("control_feasible", &study::DesignPoint::control_feasible)
      .def_readonly("pull_out", &study::DesignPoint::pull_out, "N")
      .def_readonly("actuator_force", &study::DesignPoint::actuator_force, "N")
      .def_readonly("acceleration", &study::DesignPoint::acceleration, "m/s^2")
      .def_readonly("objective", &study::DesignPoint::objective)
      .def_readonly("hinges", &study::DesignPoint::hinges)
      .def_readonly("f_bar", &study::DesignPoint::f_bar, "nominal contact forces, N")
      .def_readonly("contacts", &study::DesignPoint::contacts)
      .def_readonly("constraints", &study::DesignPoint::constraints)
      .def_readonly("held", &study::DesignPoint::held, "fraction of the grasp check held")
      .def_readonly("sensors", &study::DesignPoint::sensors)
      .def("feasible", &study::DesignPoint::feasible);
  py::class_<study::DesignVariable>(m, "DesignVariable", "A value the optimiser moves, in its unit.")
      .def_readonly("key", &study::DesignVariable::key)
      .def_readonly("unit", &study::DesignVariable::unit)
      .def_readonly("start", &study::DesignVariable::start)
      .def_readonly("lower", &study::DesignVariable::lower)
      .def_readonly("upper", &study::DesignVariable::upper);
  py::class_<study::DesignResult>(m, "DesignResult", "The start and the optimised design, and how the optimiser got there.")
      .def_readonly("start", &study::DesignResult::start)
      .def_readonly("best", &study::DesignResult::best)
      .def_readonly("sensors", &study::DesignResult::sensors)
      .def_readonly("evaluations", &study::DesignResult::evaluations)
      .def_readonly("gradients", &study::DesignResult::gradients)
      .def_readonly("message", &study::DesignResult::message)
      .def_readonly("converged", &study::DesignResult::converged)
      .def_readonly("neighbours", &study::DesignResult::neighbours)
      .def_readonly("better_neighbours", &study::DesignResult::better_neighbours)
      .def_readonly("seconds", &study::DesignResult::seconds);

  m.def(
      "optimize",
      [](py::object study, const py::object& set, const std::optional<std::string>& table, const std::optional<int>& max_evaluations,
         const std::optional<std::string>& path) -> py::tuple {
        // a Study (edited in Python) or a path (None: the embedded default) with --set overrides
        if (path) {
          if (!study.is_none()) throw InputError("path", *path, "None when study is given (study takes a path too)");
          study = py::str(*path);
        }
        const bool given = py::isinstance<study::Study>(study);
        study::OptimizeSetup setup;
        if (given) {
          if (!set.is_none()) throw InputError("set", py::str(set).cast<std::string>(), "None with a Study: set its values with Study.set");
          setup = study::read_optimize_setup(study.cast<const study::Study&>(), table.value_or(""), "optimize table");
        } else {
          const std::string file = study.is_none() ? std::string() : study.cast<std::string>();
          const std::string source = study::study_source(file);
          const std::string text = study::with_overrides(study::study_toml_text(file), source, override_strings(set));
          setup = study::read_optimize_setup(text, source, table.value_or(text), table ? "optimize table" : source, table.has_value());
        }
        if (max_evaluations) setup.problem.max_evaluations = *max_evaluations;
        study::DesignResult r;
        {
          py::gil_scoped_release free_gil;
          r = study::optimize_design(setup.problem);
        }
        if (given) return py::make_tuple(r, setup.problem.variables, study::optimized_study(setup, r));
        std::string warning;
        const std::string toml = study::optimized_study_text(setup, r, &warning);
        return py::make_tuple(r, setup.problem.variables, toml);
      },
      py::arg("study") = py::none(), py::arg("set") = py::none(), py::arg("table") = py::none(), py::arg("max_evaluations") = py::none(),
      py::arg("path") = py::none(),
      "flexgrip optimize: hinge geometry (and the [optimize] table's further values) for the largest pull-out force with every "
      "constraint met (docs/design.md). study: a Study, or the path of a study file (None: the embedded default); set: --set "
      "overrides of a file; table: TOML text with an [optimize] table (None: a file's own, else the defaults). Returns "
      "(DesignResult, the variables, the optimised study): a Study for a Study (variables in mm and degrees), the file's TOML "
      "with the values written in place for a path. Raises InputError for a bad table and Infeasible when no design meets the "
      "constraints. path: as study, the earlier name.");
}

}  // namespace flexgrip::python
