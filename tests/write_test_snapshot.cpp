// Writes the snapshots the Python tests open (tests/snapshot_spec_check.py with h5py, and
// tests/interop/check_readers.py with yt, swiftsimio and pynbody):
//   write_test_snapshot OUTDIR  ->  OUTDIR/snap_{1d,2d,3d,3d_gzip}.hdf5
//
// The particles are a periodic lattice of n^D points in the unit box, and every value is a
// closed-form function of the lattice index, which the Python side recomputes from ParticleIDs
// on its own (it does not trust the file):
//   id  = i0 + n (i1 + n i2)                   lattice index (i0, i1, i2), i_d in [0, n)
//   x_d = (i_d + 1/2) / n                       m = 1 / n^D  (mean density 1)
//   h   = eta / n, eta = 1.2                     support radius = 2 h (cubic spline)
//   rho = 1 + 1/2 sin(2 pi x_0)                  u = 3/2 + x_0
//   v_d = (d + 1) / 10 + x_{(d+1) mod D}         p = (gamma - 1) rho u, gamma = 5/3
// The run state written with them: step 7, time 0.125, dt 2^-10, outputs_written 3.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>

#include "sph/io/snapshot.hpp"
#include "sph/kernels/cubic_spline.hpp"

namespace {

constexpr double eta = 1.2, gamma_ad = 5.0 / 3.0;

template <int D>
void write_lattice(const std::filesystem::path& file, int n, bool compress) {
  constexpr sph::Fields F{.energy = true, .alpha = true, .velocity_gradients = true, .alpha_rate = true};
  std::size_t count = 1;
  for (int d = 0; d < D; ++d) count *= static_cast<std::size_t>(n);
  sph::Particles<D, double, F> p(count);
  for (std::size_t k = 0; k < count; ++k) {
    std::size_t rest = k;
    for (int d = 0; d < D; ++d) {
      p.x(d, static_cast<Eigen::Index>(k)) = (static_cast<double>(rest % n) + 0.5) / n;
      rest /= static_cast<std::size_t>(n);
    }
    const auto xk = p.x.col(static_cast<Eigen::Index>(k));
    for (int d = 0; d < D; ++d) p.v(d, static_cast<Eigen::Index>(k)) = (d + 1) / 10.0 + xk[(d + 1) % D];
    p.a.col(static_cast<Eigen::Index>(k)) = -xk;
    p.id[k] = static_cast<long long>(k);
    p.m[k] = 1.0 / static_cast<double>(count);
    p.h[k] = eta / n;
    p.rho[k] = 1 + 0.5 * std::sin(2 * std::numbers::pi * xk[0]);
    p.u[k] = 1.5 + xk[0];
    p.p[k] = (gamma_ad - 1) * p.rho[k] * p.u[k];
    p.cs[k] = std::sqrt(gamma_ad * p.p[k] / p.rho[k]);
    p.du[k] = -xk[0];
    p.alpha[k] = 0.1;
    p.dalpha[k] = 0.0;
    p.divv[k] = 1.0;
    p.curlv[k] = 0.0;
  }
  sph::io::SnapshotMeta meta;
  meta.scene = "lattice";
  sph::io::set_kernel<sph::CubicSpline<D>>(meta);
  meta.gamma = gamma_ad;
  meta.eta = eta;
  meta.viscosity = "Monaghan 1997 signal velocity, alpha = 1, beta = 2";
  meta.params = {{"Scene:lattice_n", std::to_string(n)}, {"Viscosity:alpha", "1"}, {"Viscosity:beta", "2"}};
  sph::Box<D> box;
  box.periodic.fill(true);
  sph::io::set_box(meta, box);
  meta.time = 0.125;
  meta.compress = compress;
  sph::RunState state{.step = 7, .time = 0.125, .dt = 1.0 / 1024, .outputs_written = 3};
  sph::io::write_snapshot(file, p, meta, &state);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    write_lattice<1>(dir / "snap_1d.hdf5", 64, false);
    write_lattice<2>(dir / "snap_2d.hdf5", 24, false);
    write_lattice<3>(dir / "snap_3d.hdf5", 16, false);
    write_lattice<3>(dir / "snap_3d_gzip.hdf5", 16, true);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_test_snapshot: %s\n", e.what());
    return 1;
  }
  return 0;
}
