// The precompiled header of the C++ test executables (CMakeLists.txt, TSE3GNC_TEST_PCH): what most test files
// include, parsed once per build instead of once per file. Only include-guarded headers whose declarations
// the tests see anyway: gtest, Eigen, the standard library and the library headers that most tests reach
// (the closed loop includes the filters, the dynamics, the controller and the guidance). Test-local headers
// (the fixtures; test_alloc_counter.hpp, which interposes malloc) stay out: only their users see them.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/lie/so3.hpp"
#include "tse3gnc/sim/closed_loop.hpp"
