#pragma once
// The scenes several test files run, compiled once (compiled_scenes.cpp, library
// sph_test_scenes) instead of once in every unity batch that uses them: the build includes this
// header before each test translation unit (tests/CMakeLists.txt), so that no batch instantiates
// them again. A test may use any other scene: it is compiled where it is used.
#include "sph/kernels/cubic_spline.hpp"
#include "sph/physics/eos.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

#define SPH_TEST_COMPILED_SCENES(X)                         \
  X(sph::Scene<1, double, sph::CubicSpline, sph::IdealGas>) \
  X(sph::Scene<3, double, sph::CubicSpline, sph::IdealGas>) \
  X(sph::Scene<3, double, sph::CubicSpline, sph::IdealGas, sph::Fields{.gravity = true}>)

#define SPH_TEST_DECLARE_SCENE(...) extern template class sph::Simulation<__VA_ARGS__>;
SPH_TEST_COMPILED_SCENES(SPH_TEST_DECLARE_SCENE)
#undef SPH_TEST_DECLARE_SCENE
