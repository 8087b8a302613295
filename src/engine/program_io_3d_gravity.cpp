// Snapshot I/O and the run loop of the 3-D program store and scenes with self-gravity, compiled
// once (declared extern in program_io.hpp).
#include "engine/program_io.hpp"

#define SPH_INSTANTIATE_PROGRAM_IO(P, D) SPH_PROGRAM_IO_FUNCTIONS(, P, D)
SPH_PROGRAM_IO_3D_GRAVITY(SPH_INSTANTIATE_PROGRAM_IO)

#define SPH_INSTANTIATE_PROGRAM_GRAVITY_RUN(K) SPH_PROGRAM_RUN_FUNCTIONS(, sph::programs::ProgramGravityScene<sph::K>)
SPH_PROGRAM_GRAVITY_SCENES(SPH_INSTANTIATE_PROGRAM_GRAVITY_RUN)
