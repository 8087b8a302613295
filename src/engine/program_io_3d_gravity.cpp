// Snapshot I/O of the 3-D program store with self-gravity, compiled once (declared extern in
// program_io.hpp).
#include "engine/program_io.hpp"

#define SPH_INSTANTIATE_PROGRAM_IO(P, D) SPH_PROGRAM_IO_FUNCTIONS(, P, D)
SPH_PROGRAM_IO_3D_GRAVITY(SPH_INSTANTIATE_PROGRAM_IO)
