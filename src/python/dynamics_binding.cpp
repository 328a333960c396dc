// bipedsim.load_model and the rigid-body algorithms on NumPy states: the mass matrix (CRBA),
// bias forces and inverse dynamics (RNEA), forward dynamics (ABA), as `bipedsim dynamics`
// computes them.
#include <string>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "dynamics/dynamics.hpp"
#include "python/bindings.hpp"
#include "python/convert.hpp"

namespace bipedsim::python {
namespace {

std::string coordinates_text(const Model& model) {
  std::string text = "one value per coordinate of " + model.name() + " (";
  const auto& names = model.coordinate_names();
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? ", " : "") + names[i];
  return text + ")";
}

VecX coordinates(const Model& model, const py::handle& values, const char* what) {
  return to_vector(values, what, model.nq(), coordinates_text(model));
}

py::array_t<double> mass_matrix_of(const ModelHandle& h, const py::handle& q_in) {
  const Model& model = *h.model;
  const VecX q = coordinates(model, q_in, "q");
  DynamicsData data(model);
  MatX mass;
  mass_matrix(model, q, mass, data);
  return to_array(mass);
}

py::array_t<double> bias_of(const ModelHandle& h, const py::handle& q_in, const py::handle& qd_in) {
  const Model& model = *h.model;
  const VecX q = coordinates(model, q_in, "q");
  const VecX qd = coordinates(model, qd_in, "qd");
  DynamicsData data(model);
  VecX bias;
  bias_forces(model, q, qd, bias, data);
  return to_array(bias);
}

py::array_t<double> forward_of(const ModelHandle& h, const py::handle& q_in,
                               const py::handle& qd_in, const py::handle& tau_in) {
  const Model& model = *h.model;
  const VecX q = coordinates(model, q_in, "q");
  const VecX qd = coordinates(model, qd_in, "qd");
  const VecX tau = to_vector(tau_in, "tau", model.nq(),
                             coordinates_text(model) +
                                 ", zero on unactuated ones; Model.actuated_coordinates says "
                                 "where the joint torques go");
  DynamicsData data(model);
  VecX qdd;
  forward_dynamics(model, q, qd, tau, {}, qdd, data);
  return to_array(qdd);
}

py::array_t<double> inverse_of(const ModelHandle& h, const py::handle& q_in,
                               const py::handle& qd_in, const py::handle& qdd_in) {
  const Model& model = *h.model;
  const VecX q = coordinates(model, q_in, "q");
  const VecX qd = coordinates(model, qd_in, "qd");
  const VecX qdd = coordinates(model, qdd_in, "qdd");
  DynamicsData data(model);
  VecX tau;
  inverse_dynamics(model, q, qd, qdd, {}, tau, data);
  return to_array(tau);
}

}  // namespace

void bind_dynamics(py::module_& m) {
  py::class_<ModelHandle>(m, "Model",
                          "A model file read, checked and compiled (bipedsim.load_model, or "
                          "Scenario.model). q and qd follow coordinate_names.")
      .def_property_readonly("name", [](const ModelHandle& h) { return h.model->name(); })
      .def_property_readonly(
          "nq", [](const ModelHandle& h) { return h.model->nq(); },
          "Number of coordinates (the size of q, qd, qdd and tau).")
      .def_property_readonly("coordinate_names",
                             [](const ModelHandle& h) { return h.model->coordinate_names(); })
      .def_property_readonly("actuated_joint_names",
                             [](const ModelHandle& h) { return h.model->actuated_joint_names(); })
      .def_property_readonly(
          "actuated_coordinates",
          [](const ModelHandle& h) { return h.model->actuated_coordinates(); },
          "Index in q of each actuated joint's coordinate, in actuated_joint_names order.")
      .def_property_readonly("total_mass_kg",
                             [](const ModelHandle& h) { return h.model->total_mass_kg(); })
      .def_property_readonly("gravity_mps2",
                             [](const ModelHandle& h) { return h.model->gravity_mps2(); })
      .def("__repr__", [](const ModelHandle& h) {
        return fmt::format("<bipedsim.Model {}: {} coordinates, {} actuated joints, {} kg>",
                           h.model->name(), h.model->nq(), h.model->actuated_coordinates().size(),
                           h.model->total_mass_kg());
      });

  m.def(
      "load_model",
      [](const py::object& path) {
        return ModelHandle{std::make_shared<const Model>(load_model(path_text(path)))};
      },
      py::arg("path"),
      "Reads a model file (YAML, docs/model_format.md). Raises bipedsim.InputError with the "
      "file, line and what was expected.");
  m.def("mass_matrix", &mass_matrix_of, py::arg("model"), py::arg("q"),
        "M(q), an (nq, nq) array: symmetric positive definite (composite rigid body algorithm).");
  m.def("bias_forces", &bias_of, py::arg("model"), py::arg("q"), py::arg("qd"),
        "h(q, qd), an (nq,) array: gravity, Coriolis and centrifugal forces.");
  m.def("forward_dynamics", &forward_of, py::arg("model"), py::arg("q"), py::arg("qd"),
        py::arg("tau"),
        "qdd from M(q) qdd + h(q, qd) = tau (articulated-body algorithm); tau has one "
        "generalized force per coordinate.");
  m.def("inverse_dynamics", &inverse_of, py::arg("model"), py::arg("q"), py::arg("qd"),
        py::arg("qdd"), "tau = M(q) qdd + h(q, qd), an (nq,) array (recursive Newton-Euler).");
}

}  // namespace bipedsim::python
