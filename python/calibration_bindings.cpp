/// @file The calibration (study/calibration.hpp) in Python: study values fitted to BLM matrices,
/// each trial value set on the study by key and checked (study::StudyVariation), as `flexgrip
/// calibrate` does; on a Study or a study file.

#include "errors/errors.hpp"
#include "python/bindings.hpp"
#include "study/calibration.hpp"
#include "study/study_document.hpp"
#include "study/study_file.hpp"
#include "study/study_keys.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

namespace py = pybind11;

namespace flexgrip::python {

void bind_calibration(py::module_& m) {
  py::class_<study::ItemMisfit>(m, "ItemMisfit", "One data item's misfit before and after the fit.")
      .def_readonly("name", &study::ItemMisfit::name)
      .def_readonly("measure", &study::ItemMisfit::measure, "e.g. \"relative Frobenius\"")
      .def_readonly("before", &study::ItemMisfit::before)
      .def_readonly("after", &study::ItemMisfit::after);
  py::class_<study::CalibrationResult>(m, "CalibrationResult", "Fitted values (in each free value's unit), their errors and the misfits.")
      .def_readonly("values", &study::CalibrationResult::values, "fitted, in each free value's unit")
      .def_readonly("std_errors", &study::CalibrationResult::std_errors, "same units")
      .def_readonly("correlation", &study::CalibrationResult::correlation)
      .def_readonly("at_bound", &study::CalibrationResult::at_bound)
      .def_readonly("undetermined", &study::CalibrationResult::undetermined, "keys the data do not determine")
      .def_readonly("misfits", &study::CalibrationResult::misfits)
      .def_readonly("cost_before", &study::CalibrationResult::cost_before, "1/2 sum r^2")
      .def_readonly("cost_after", &study::CalibrationResult::cost_after)
      .def_readonly("iterations", &study::CalibrationResult::iterations)
      .def_readonly("converged", &study::CalibrationResult::converged)
      .def_readonly("message", &study::CalibrationResult::message)
      .def_readonly("seconds", &study::CalibrationResult::seconds);

  m.def(
      "calibrate",
      [](const py::list& free, const py::dict& matrices, const py::object& path, const py::object& weights, int max_iterations) {
        // a Study (its values in mm, degrees, else SI) or a study file's text (values in the file's units)
        const bool given = py::isinstance<study::Study>(path);
        std::shared_ptr<study::StudyDocument> doc;
        std::optional<study::Study> base;
        if (given) {
          base = path.cast<study::Study>();
          study::validate(*base);
        } else {
          const std::string file = path.is_none() ? std::string() : path.cast<std::string>();
          doc = std::make_shared<study::StudyDocument>(study::study_toml_text(file), study::study_source(file));
          base = doc->study();
        }
        const study::ValueLookup value_of = given ? study::lookup(*base) : doc->lookup();
        study::CalibrationProblem p;
        p.max_iterations = max_iterations;
        for (const auto& item : free) {
          const auto t = item.cast<py::tuple>();
          if (t.size() != 3)
            throw InputError("free", py::str(item).cast<std::string>(), "(key, min, max) with min and max in the key's unit");
          study::FreeValue v;
          v.key = study::canonical_key(t[0].cast<std::string>());
          const study::DocumentValue dv = value_of(v.key, "free " + v.key);
          v.unit = dv.unit;
          v.start = dv.value;
          v.lower = t[1].cast<double>();
          v.upper = t[2].cast<double>();
          if (!(v.lower < v.upper) || !(v.start >= v.lower && v.start <= v.upper))
            throw InputError("free " + v.key, "[" + number(v.lower) + ", " + number(v.upper) + "] " + v.unit,
                             "bounds min < max around the study's value " + number(v.start) + " " + v.unit);
          p.free.push_back(v);
        }
        if (p.free.empty()) throw InputError("free", "[]", "at least one (key, min, max)");
        for (const auto& [name, value] : matrices) {
          study::MatrixTarget target;
          target.matrix = name.cast<std::string>();
          target.value = value.cast<Eigen::MatrixXd>();
          if (!weights.is_none() && weights.cast<py::dict>().contains(name)) target.weight = weights.cast<py::dict>()[name].cast<double>();
          p.matrices.push_back(target);
        }
        if (p.matrices.empty()) throw InputError("matrices", "{}", "at least one of f_bar, J_f, H_f, L_f, s_bar, J_s");
        const auto keys = p.free;
        std::vector<study::StudyVariation::Value> varied;
        for (const auto& k : keys) varied.push_back({k.key, k.unit});
        const auto variation = std::make_shared<const study::StudyVariation>(*base, varied, "free");
        p.study_at = [variation](const Eigen::VectorXd& v) { return variation->at(std::vector<double>(v.begin(), v.end())); };
        study::CalibrationResult r;
        {
          py::gil_scoped_release free_gil;
          r = study::calibrate(p);
        }
        study::Study calibrated = variation->at(std::vector<double>(r.values.begin(), r.values.end()));
        if (given) return py::make_tuple(r, calibrated, py::none());
        for (std::size_t i = 0; i < keys.size(); ++i) doc->set(keys[i].key, r.values(static_cast<Eigen::Index>(i)));
        return py::make_tuple(r, calibrated, doc->text(10));
      },
      py::arg("free"), py::arg("matrices"), py::arg("path") = py::none(), py::arg("weights") = py::none(), py::arg("max_iterations") = 60,
      "Fits study values to BLM matrices (flexgrip calibrate's Levenberg-Marquardt, Ceres): free is a list of (key, "
      "min, max) with the bounds in the unit the study file writes the key in (\"gripper.distal_lever\", 2, 15 for "
      "mm); matrices a dict {\"f_bar\": array, \"J_f\": ..., ...} in SI, weights an optional dict of the same keys. "
      "path: a Study (bounds in mm, degrees, else SI) or a study file (None: the embedded default). Returns "
      "(CalibrationResult, the calibrated Study, its TOML with the values written in place; None for a Study).");
}

}  // namespace flexgrip::python
