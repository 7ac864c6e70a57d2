// The compiled core of the Python package: tse3gnc._core, one submodule per area.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "tse3gnc compiled core (C++/Eigen). Use the tse3gnc package, not this module directly.";
  tse3gnc::bind_lie(m.def_submodule("lie", "SO(3)/SE(3) Lie-group operations (docs/design.md section 3)"));
  tse3gnc::bind_dynamics(m.def_submodule("dynamics", "Gravity fields, rigid-body dynamics and integrators"));
  tse3gnc::bind_filter(m.def_submodule("filter", "Filters on TSE(3): Ukf, Ekf, Iekf"));
  tse3gnc::bind_control(m.def_submodule("control", "Geometric tracking control and guidance"));
  tse3gnc::bind_gravity_hifi(m.attr("dynamics").cast<pybind11::module_>());
  tse3gnc::bind_sim(m.def_submodule("sim", "Closed-loop simulation"));
  tse3gnc::bind_sensors(
      m.def_submodule("sensors", "Sensor models: camera, laser altimeter, star tracker, gyro"));
  tse3gnc::bind_optical(m.attr("sim").cast<pybind11::module_>());
}
