#pragma once
// The restart group of a snapshot, /SPH/Restart: what a run needs besides the particles to
// continue exactly as an uninterrupted one would (docs/snapshot-format.md, "Restarts").
//
//   attributes   every RunState member (step, time, dt, ...) in full precision, through
//                RunState::for_each_member, so a member added there is saved without touching
//                this file; plus Dimension, Scalar type and Fields, which a restart checks
//                against the scene's store (same dimension, precision and field set)
//   Fields/      one hard link per store field (x, v, a, ..., du, alpha, ...) to its dataset in
//                PartType0: the snapshot's datasets are the store in its own precision, so the
//                restart reuses them instead of storing the particles twice
//   TimeSteps    (a run on time bins only) the step each particle allows next, in store order
//                (integrate/time_bins.hpp): the bins of the next synchronisation interval
//
// write_snapshot(file, p, meta, &state) writes the group; read_snapshot<P>(file, &meta, &state)
// checks and reads it (and then needs every field of P in the file).
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>

#include "sph/core/errors.hpp"
#include "sph/integrate/state.hpp"
#include "sph/io/hdf5_data.hpp"
#include "sph/io/snapshot_layout.hpp"

namespace sph::io {

namespace detail {

/// Write /SPH/Restart (the group /SPH must exist) for a store of kind P whose datasets are in
/// /PartType0 already.
template <class P>
void write_restart_group(const h5::Node& root, const RunState& state, const std::vector<double>* time_steps = nullptr) {
  const h5::Node sph = h5::open_group(root, engine_group);
  const h5::Node g = h5::create_group(sph, "Restart");
  RunState::for_each_member(state, [&](std::string_view member, const auto& value) {
    h5::write_attribute(g, std::string(member), value);
  });
  h5::write_attribute(g, "Dimension", P::dim);
  h5::write_string_attribute(g, "Scalar type", scalar_type_name<typename P::Scalar>());
  h5::write_string_attribute(g, "Fields", field_list<P>());
  if (time_steps) {
    h5::Node ds = h5::create_dataset(g, "TimeSteps", time_steps->data(), {time_steps->size()}, {});
    h5::close(ds);
  }
  const h5::Node links = h5::create_group(g, "Fields");
  P::zip_fields([&](std::string_view field) {
    h5::link(root, std::string("/") + gas_group + "/" + std::string(layout_of(field).dataset), links,
             std::string(field));
  });
}

/// Check /SPH/Restart against a store of kind P and read the RunState from it.
template <class P>
void read_restart_state(const h5::Node& root, RunState& state) {
  using S = typename P::Scalar;
  if (!h5::has_link(root, engine_group) || !h5::has_link(h5::open_group(root, engine_group), "Restart"))
    h5::fail(root.file, restart_group,
             "missing group: the file was written without a RunState, so it cannot restart a run");
  const h5::Node g = h5::open_group(h5::open_group(root, engine_group), "Restart");
  const int dim = h5::read_attribute_value<int>(g, "Dimension");
  if (dim != P::dim)
    h5::fail(g.file, g.label(), message("was written by a ", dim, "-D run, the scene is ", P::dim, "-D"));
  const std::string type = h5::read_string_attribute(g, "Scalar type");
  if (type != scalar_type_name<S>())
    h5::fail(g.file, g.label(),
             message("was written in ", type, ", the scene computes in ", scalar_type_name<S>(),
                     " (a restart must continue in the same precision)"));
  const std::string fields = h5::read_string_attribute(g, "Fields");
  if (fields != field_list<P>())
    h5::fail(g.file, g.label(),
             message("holds the fields {", fields, "} but the scene stores {", field_list<P>(),
                     "}: restart with the settings of the run that wrote it"));
  RunState::for_each_member(state, [&](std::string_view member, auto& value) {
    using T = std::decay_t<decltype(value)>;
    const std::string name(member);
    if constexpr (std::is_integral_v<T>) {
      // A float attribute would be truncated silently by the conversion.
      const h5::Handle a = h5::open_attribute(g, name);
      const h5::Handle t = h5::type_handle(H5Aget_type(a.get()), g.file, g.label(), "cannot read attribute type");
      if (H5Tget_class(t.get()) != H5T_INTEGER)
        h5::fail(g.file, g.label(), message("attribute '", name, "' must be an integer"));
    }
    value = h5::read_attribute_value<T>(g, name);
  });
  // A state no run can have: refused here rather than continued from.
  auto bad = [&](const char* member, auto value, const char* why) {
    h5::fail(g.file, g.label(), message("attribute '", member, "' is ", value, " (", why, ")"));
  };
  if (state.step < 0) bad("step", state.step, "must be >= 0");
  if (state.outputs_written < 0) bad("outputs_written", state.outputs_written, "must be >= 0");
  if (!std::isfinite(state.time)) bad("time", state.time, "must be finite");
  if (!(state.dt >= 0) || !std::isfinite(state.dt)) bad("dt", state.dt, "must be finite and >= 0");
  if (!(state.dt_next >= 0) || !std::isfinite(state.dt_next)) bad("dt_next", state.dt_next, "must be finite and >= 0");
}

}  // namespace detail

/// True if `file` is an HDF5 file with a restart group (does not check it further).
inline bool has_restart(const std::filesystem::path& file) {
  h5::QuietErrors quiet;
  if (H5Fis_hdf5(file.c_str()) <= 0) return false;
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) return false;
  const h5::Node root{h5::Handle(id, H5Fclose), file.string(), ""};
  return H5Lexists(root.id(), engine_group, H5P_DEFAULT) > 0 && H5Lexists(root.id(), restart_group, H5P_DEFAULT) > 0;
}

}  // namespace sph::io
