// Snapshot I/O of the 2-D program store, compiled once (declared extern in program_io.hpp).
#include "engine/program_io.hpp"

#define SPH_INSTANTIATE_PROGRAM_IO(P, D) SPH_PROGRAM_IO_FUNCTIONS(, P, D)
SPH_PROGRAM_IO_2D(SPH_INSTANTIATE_PROGRAM_IO)
