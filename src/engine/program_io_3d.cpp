// Snapshot I/O and the run loop of the 3-D program store and scenes, compiled once (declared
// extern in program_io.hpp).
#include "engine/program_io.hpp"

#define SPH_INSTANTIATE_PROGRAM_IO(P, D) SPH_PROGRAM_IO_FUNCTIONS(, P, D)
SPH_PROGRAM_IO_3D(SPH_INSTANTIATE_PROGRAM_IO)

#define SPH_INSTANTIATE_PROGRAM_RUN(D, K) SPH_PROGRAM_RUN_FUNCTIONS(, sph::programs::ProgramScene<D, sph::K>)
SPH_PROGRAM_SCENES_OF_DIM(SPH_INSTANTIATE_PROGRAM_RUN, 3)
