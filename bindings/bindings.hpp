// One binding function per area, each defined in its own source file (bindings/<area>.cpp).
#pragma once

#include <pybind11/pybind11.h>

namespace tse3gnc {
void bind_lie(pybind11::module_ m);       // bindings/lie.cpp
void bind_dynamics(pybind11::module_ m);  // bindings/dynamics.cpp (gravity fields, wrench, integrators)
void bind_filter(pybind11::module_ m);    // bindings/filter.cpp (Ukf, Ekf, Iekf)
void bind_control(pybind11::module_ m);   // bindings/control.cpp (controller and guidance)
void bind_sim(pybind11::module_ m);       // bindings/sim.cpp
void bind_gravity_hifi(
    pybind11::module_ m);  // bindings/gravity_hifi.cpp (harmonics, polyhedron, SRP; on dynamics)
void bind_sensors(pybind11::module_ m);  // bindings/sensors.cpp (camera, altimeter, star tracker, gyro)
void bind_optical(
    pybind11::module_ m);  // bindings/optical.cpp (the closed loop on optical navigation; on sim)
}  // namespace tse3gnc
