// The scenes of compiled_scenes.hpp, instantiated once for every test executable.
#include "compiled_scenes.hpp"

#define SPH_TEST_INSTANTIATE_SCENE(...) template class sph::Simulation<__VA_ARGS__>;
SPH_TEST_COMPILED_SCENES(SPH_TEST_INSTANTIATE_SCENE)
