#pragma once
// The run loop's outputs as HDF5 snapshots in a directory: output k is DIR/snapshot_kkkk.hdf5
// (at least four digits), written by io::write_snapshot(path, sim, info) with the restart group
// and RunState::outputs_written = k + 1, so that io::restart_from continues after it.
// Needs sph::io (HDF5).
//
//   opt.write = sph::run::snapshot_writer<Scene>("out/sod", {.scene = "sod"});
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "sph/core/errors.hpp"
#include "sph/io/simulation_snapshot.hpp"
#include "sph/simulation.hpp"

namespace sph::run {

/// DIR/snapshot_kkkk.hdf5.
inline std::filesystem::path snapshot_path(const std::filesystem::path& dir, std::int64_t k) {
  if (k < 0) throw InputError(message("snapshot_path: output index ", k, " (must be >= 0)"));
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%04lld.hdf5", static_cast<long long>(k));
  return dir / name;
}

/// A RunOptions::write that writes output k to snapshot_path(dir, k) with the metadata of
/// io::snapshot_meta(sim, info) and returns the path. The directory must exist (the writer's
/// InputError names the path otherwise).
template <class Scene>
auto snapshot_writer(std::filesystem::path dir, io::SnapshotInfo info = {}) {
  return [dir = std::move(dir), info = std::move(info)](const Simulation<Scene>& sim, std::int64_t k) {
    io::SnapshotInfo at = info;
    at.outputs_written = k + 1;
    const std::filesystem::path file = snapshot_path(dir, k);
    io::write_snapshot(file, sim, at);
    return file.string();
  };
}

}  // namespace sph::run
