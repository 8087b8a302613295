#pragma once
// Snapshot writing and reading (sph/io) of the programs' particle stores (program_scenes.hpp),
// and the run loop, the snapshot of a Simulation and the restart from one for each program scene,
// compiled once in the engine library (program_io_*.cpp, libraries sph_engine_io_*) instead of
// in every program that writes or restarts: the HDF5 code of one store, and the run loop of a
// program's scenes, each cost about as much to compile as the program's own code. A program that
// includes this header links the libraries of the dimensions it runs (src/apps/CMakeLists.txt:
// its needs line).
#include <filesystem>
#include <vector>

#include "engine/program_scenes.hpp"
#include "sph/io/simulation_restart.hpp"
#include "sph/io/simulation_snapshot.hpp"
#include "sph/io/snapshot_reader.hpp"
#include "sph/io/snapshot_writer.hpp"
#include "sph/run/run_loop.hpp"

namespace sph::programs {
template <int D>
using ProgramParticles = Particles<D, double, program_fields>;
using ProgramGravityParticles = Particles<3, double, program_fields | Fields{.gravity = true}>;
}  // namespace sph::programs

// X(Particles type, D) for every store of program_scenes.hpp.
#define SPH_PROGRAM_IO_1D(X) X(sph::programs::ProgramParticles<1>, 1)
#define SPH_PROGRAM_IO_2D(X) X(sph::programs::ProgramParticles<2>, 2)
#define SPH_PROGRAM_IO_3D(X) X(sph::programs::ProgramParticles<3>, 3)
#define SPH_PROGRAM_IO_3D_GRAVITY(X) X(sph::programs::ProgramGravityParticles, 3)

#define SPH_PROGRAM_IO_FUNCTIONS(EXTERN, P, D)                                                                      \
  EXTERN template void sph::io::write_snapshot<D, double, P::fields>(const std::filesystem::path&, const P&,        \
                                                                     const sph::io::SnapshotMeta&,                  \
                                                                     const sph::RunState*,                          \
                                                                     const sph::Collisionless<double>*,             \
                                                                     const std::vector<double>*);                   \
  EXTERN template P sph::io::read_snapshot<P>(const std::filesystem::path&, sph::io::SnapshotMeta*, sph::RunState*, \
                                              const sph::io::ReadOptions&);

#define SPH_DECLARE_PROGRAM_IO(P, D) SPH_PROGRAM_IO_FUNCTIONS(extern, P, D)
SPH_PROGRAM_IO_1D(SPH_DECLARE_PROGRAM_IO)
SPH_PROGRAM_IO_2D(SPH_DECLARE_PROGRAM_IO)
SPH_PROGRAM_IO_3D(SPH_DECLARE_PROGRAM_IO)
SPH_PROGRAM_IO_3D_GRAVITY(SPH_DECLARE_PROGRAM_IO)
#undef SPH_DECLARE_PROGRAM_IO

// The functions of a scene (the scene type is __VA_ARGS__: it holds a comma).
#define SPH_PROGRAM_RUN_FUNCTIONS(EXTERN, ...)                                                                         \
  EXTERN template sph::run::RunResult sph::run::run<__VA_ARGS__>(sph::Simulation<__VA_ARGS__>&,                        \
                                                                 const sph::run::RunOptions<__VA_ARGS__>&);            \
  EXTERN template sph::Simulation<__VA_ARGS__> sph::io::restart_from<__VA_ARGS__>(const std::filesystem::path&,        \
                                                                                  const sph::Parameters<__VA_ARGS__>&, \
                                                                                  const sph::io::RestartExpect&,       \
                                                                                  sph::io::SnapshotMeta*);             \
  EXTERN template void sph::io::write_snapshot<__VA_ARGS__>(const std::filesystem::path&,                              \
                                                            const sph::Simulation<__VA_ARGS__>&,                       \
                                                            const sph::io::SnapshotInfo&);
#define SPH_DECLARE_PROGRAM_RUN(D, K) SPH_PROGRAM_RUN_FUNCTIONS(extern, sph::programs::ProgramScene<D, sph::K>)
SPH_PROGRAM_SCENES_OF_DIM(SPH_DECLARE_PROGRAM_RUN, 1)
SPH_PROGRAM_SCENES_OF_DIM(SPH_DECLARE_PROGRAM_RUN, 2)
SPH_PROGRAM_SCENES_OF_DIM(SPH_DECLARE_PROGRAM_RUN, 3)
#undef SPH_DECLARE_PROGRAM_RUN
#define SPH_DECLARE_PROGRAM_GRAVITY_RUN(K) SPH_PROGRAM_RUN_FUNCTIONS(extern, sph::programs::ProgramGravityScene<sph::K>)
SPH_PROGRAM_GRAVITY_SCENES(SPH_DECLARE_PROGRAM_GRAVITY_RUN)
#undef SPH_DECLARE_PROGRAM_GRAVITY_RUN
