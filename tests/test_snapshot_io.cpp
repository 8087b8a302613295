// ctest-labels: unit
// ctest-needs: io
// HDF5 snapshots: what is written is what is read back, bit for bit, in 1, 2 and 3 dimensions
// and both precisions; the metadata survives; compression is lossless; initial-condition files
// in GADGET's conventions (singular names, scalar BoxSize, masses in MassTable, h = support
// radius) are read with the smoothing lengths converted to the engine's convention.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "io_test_support.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/io/unit_conversion.hpp"
#include "sph/kernels.hpp"

namespace test_snapshot_io {

namespace {

constexpr sph::Fields everything{
    .energy = true, .xsph = true, .continuity = true, .alpha = true, .velocity_gradients = true, .alpha_rate = true};
constexpr sph::Fields isothermal{.energy = false};

template <class P>
sph::io::SnapshotMeta meta_for() {
  sph::io::SnapshotMeta meta;
  meta.scene = "round-trip";
  sph::io::set_kernel<sph::CubicSpline<P::dim>>(meta);
  return meta;
}

}  // namespace

TEMPLATE_TEST_CASE("snapshot round trip restores every field bit for bit", "[io]",
                   (sph::Particles<1, double, everything>), (sph::Particles<2, double, everything>),
                   (sph::Particles<3, double, everything>), (sph::Particles<3, float, everything>),
                   (sph::Particles<2, float, isothermal>), (sph::Particles<3>)) {
  using P = TestType;
  sph::test::TempDir dir("roundtrip");
  const P p = sph::test::random_store<P>(1237, 42);
  const auto file = dir / "snap.hdf5";
  sph::io::write_snapshot(file, p, meta_for<P>());

  // Every field the store has is in the file (vectors padded to N x 3 on disk), and comes back
  // with the same bits in the same particle order.
  const P q = sph::io::read_snapshot<P>(file);
  REQUIRE(q.size() == p.size());
  CHECK(sph::test::differing_fields(p, q).empty());
  // The file is complete under its name and nothing else is left in the directory.
  CHECK(dir.entries() == std::vector<std::string>{"snap.hdf5"});
}

TEST_CASE("snapshot metadata is written and read back", "[io]") {
  using P = sph::Particles<2, double>;
  sph::test::TempDir dir("meta");
  const P p = sph::test::random_store<P>(100, 3, -0.5, 0.5);
  sph::io::SnapshotMeta meta;
  meta.scene = "kelvin-helmholtz";
  sph::io::set_kernel<sph::WendlandC2<2>>(meta);
  meta.gamma = 1.4;
  meta.eta = 1.3;
  meta.viscosity = "Monaghan 1997 signal velocity, alpha = 1, beta = 2, Balsara switch";
  meta.params = {{"Scene:shear_velocity", "0.5"}, {"TimeIntegration:cfl", "0.3"}};
  sph::Box<2> box;
  box.lo << -0.5, -0.25;
  box.hi << 0.5, 0.75;
  box.periodic = {true, false};
  sph::io::set_box(meta, box);
  meta.time = 1.0 / 3.0;
  meta.units = {.mass = 1.989e33, .length = 3.086e21, .time = 3.156e16, .current = 1, .temperature = 1};
  const auto file = dir / "kh.hdf5";
  sph::io::write_snapshot(file, p, meta);

  sph::io::SnapshotMeta back;
  const P q = sph::io::read_snapshot<P>(file, &back);
  CHECK(sph::test::differing_fields(p, q).empty());
  CHECK(back.scene == meta.scene);
  CHECK(back.kernel == "wendland-c2");
  CHECK(back.kernel_gamma == 2.0);
  CHECK(back.gamma == 1.4);
  CHECK(back.eta == 1.3);
  CHECK(back.viscosity == meta.viscosity);
  CHECK(back.params == meta.params);
  CHECK(back.time == meta.time);
  CHECK(back.units == meta.units);
  CHECK(back.dimension == 2);
  CHECK(back.num_part[0] == 100);
  CHECK(back.code == "SWIFT");
  CHECK(back.engine == sph::io::engine_name);
  CHECK(back.engine_version == sph::io::engine_version);
  CHECK_FALSE(back.compress);
  const sph::Box<2> b = sph::io::box_of<2>(back);
  CHECK(b.lo == box.lo);
  CHECK(b.hi == box.hi);
  CHECK(b.periodic == box.periodic);
}

TEST_CASE("gzip + shuffle compression is lossless and smaller on smooth data", "[io]") {
  using P = sph::Particles<3, double>;
  sph::test::TempDir dir("gzip");
  // A smooth lattice (what snapshots hold) compresses; random mantissas would not.
  const std::size_t n = 20;
  P p(n * n * n);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double x = double(k % n) / n, y = double(k / n % n) / n, z = double(k / (n * n)) / n;
    p.x.col(static_cast<Eigen::Index>(k)) << x, y, z;
    p.m[k] = 1.0 / double(p.size());
    p.h[k] = 1.2 / n;
    p.rho[k] = 1;
    p.u[k] = 2.5;
  }
  sph::io::SnapshotMeta meta = meta_for<P>();
  sph::io::write_snapshot(dir / "plain.hdf5", p, meta);
  meta.compress = true;
  meta.compression_level = 6;
  sph::io::write_snapshot(dir / "gzip.hdf5", p, meta);

  sph::io::SnapshotMeta back;
  const P q = sph::io::read_snapshot<P>(dir / "gzip.hdf5", &back);
  CHECK(back.compress);
  CHECK(sph::test::differing_fields(p, q).empty());
  const auto plain = std::filesystem::file_size(dir / "plain.hdf5");
  const auto gzip = std::filesystem::file_size(dir / "gzip.hdf5");
  INFO("plain " << plain << " bytes, gzip " << gzip << " bytes");
  CHECK(gzip * 3 < plain);  // 9 zero/constant fields of 18: at least a factor 3
}

TEST_CASE("an empty store writes and reads", "[io]") {
  using P = sph::Particles<3, double>;
  sph::test::TempDir dir("empty");
  sph::io::SnapshotMeta meta = meta_for<P>();
  meta.compress = true;  // no chunks for empty datasets
  sph::io::write_snapshot(dir / "empty.hdf5", P{}, meta);
  CHECK(sph::io::read_snapshot<P>(dir / "empty.hdf5").size() == 0);
}

TEST_CASE("smoothing lengths are converted between kernel conventions", "[io]") {
  using P = sph::Particles<3, double>;
  sph::test::TempDir dir("hconv");
  const P p = sph::test::random_store<P>(50, 9);
  const auto file = dir / "cubic.hdf5";
  sph::io::write_snapshot(file, p, meta_for<P>());  // Kernel gamma = 2
  // Read for a Gaussian scene (support 3h): the support radius 2 h of each particle is kept.
  sph::io::SnapshotMeta back;
  const P q = sph::io::read_snapshot<P>(file, &back, nullptr, {.kernel_support = sph::Gaussian<3>::support});
  for (std::size_t i = 0; i < p.size(); ++i) CHECK(3 * q.h[i] == Approx(2 * p.h[i]).epsilon(1e-15));
  CHECK(back.kernel_gamma == 3.0);  // describes the returned h
  // Same kernel support: the values are kept exactly.
  const P r = sph::io::read_snapshot<P>(file, nullptr, nullptr, {.kernel_support = 2});
  CHECK(sph::test::differing_fields(p, r).empty());
}

namespace {

// A GADGET-flavoured initial-condition file, written with the raw C API: singular dataset
// names, float positions, unsigned ids, a scalar BoxSize, 6 particle types, the gas mass in
// MassTable, no Dimension, no HydroScheme (GADGET's SmoothingLength is the support radius),
// and some dark matter that the reader must leave alone.
void write_gadget_ic(const std::filesystem::path& file, int n_gas, double box, double mass) {
  namespace h5 = sph::io::h5;
  const std::string name = file.string();
  h5::Node root{h5::file_handle(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), name, "create"), name,
                ""};
  {
    h5::Node header = h5::create_group(root, "Header");
    h5::Handle scalar = h5::space_handle(H5Screate(H5S_SCALAR), name, "Header", "space");
    h5::Handle a = h5::attribute_handle(H5Acreate2(header.id(), "BoxSize", H5T_NATIVE_DOUBLE, scalar.get(), H5P_DEFAULT,
                                                   H5P_DEFAULT),
                                        name, "Header", "BoxSize");
    REQUIRE(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &box) >= 0);
    h5::write_attribute(header, "NumPart_ThisFile", std::vector<int>{n_gas, 5, 0, 0, 0, 0});
    h5::write_attribute(header, "NumPart_Total", std::vector<unsigned>{unsigned(n_gas), 5, 0, 0, 0, 0});
    h5::write_attribute(header, "MassTable", std::vector<double>{mass, 2.0, 0, 0, 0, 0});
    h5::write_attribute(header, "Time", 0.0);
    h5::write_attribute(header, "NumFilesPerSnapshot", 1);
  }
  h5::Node gas = h5::create_group(root, "PartType0");
  std::vector<float> x(3 * n_gas), v(3 * n_gas, 0.25f);
  std::vector<unsigned> id(n_gas);
  std::vector<float> u(n_gas), hsml(n_gas), rho(n_gas);
  for (int i = 0; i < n_gas; ++i) {
    for (int d = 0; d < 3; ++d) x[3 * i + d] = float(box) * float(i + d) / float(n_gas + 3);
    id[i] = unsigned(100 + i);
    u[i] = 1.5f + float(i);
    hsml[i] = 0.125f * float(1 + i % 4);  // support radius, GADGET's convention
    rho[i] = 1.0f;
  }
  auto put = [&](const char* ds_name, const auto* data, std::vector<hsize_t> dims) {
    h5::Node ds = h5::create_dataset(gas, ds_name, data, dims);
    h5::close(ds);
  };
  const hsize_t ng = hsize_t(n_gas);
  put("Coordinates", x.data(), {ng, 3});
  put("Velocities", v.data(), {ng, 3});
  put("ParticleIDs", id.data(), {ng});
  put("InternalEnergy", u.data(), {ng});
  put("SmoothingLength", hsml.data(), {ng});
  put("Density", rho.data(), {ng});
  h5::Node dm = h5::create_group(root, "PartType1");
  std::vector<float> xdm(15, 0.5f);
  h5::Node ds = h5::create_dataset(dm, "Coordinates", xdm.data(), {5, 3});
  h5::close(ds);
}

}  // namespace

TEST_CASE("GADGET-style initial conditions are read, with h in the engine's convention", "[io]") {
  using P = sph::Particles<3, double>;
  sph::test::TempDir dir("gadget");
  const auto file = dir / "ics.hdf5";
  const double box = 2.5, mass = 0.01;
  const int n = 40;
  write_gadget_ic(file, n, box, mass);

  // GADGET files do not say what their smoothing length means: the reader asks.
  CHECK_THROWS_WITH(sph::io::read_snapshot<P>(file), Catch::Contains(file.string()) &&
                                                         Catch::Contains("HydroScheme/Kernel gamma") &&
                                                         Catch::Contains("kernel_support"));

  sph::io::SnapshotMeta meta;
  const P p = sph::io::read_snapshot<P>(file, &meta, nullptr, {.kernel_support = sph::CubicSpline<3>::support});
  REQUIRE(p.size() == std::size_t(n));
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d)
      CHECK(p.x(d, i) == double(float(box) * float(i + d) / float(n + 3)));  // float -> double is exact
    CHECK(p.v.col(i) == Eigen::Vector3d::Constant(0.25));
    CHECK(p.id[i] == 100 + i);
    CHECK(p.m[i] == mass);  // from MassTable: there is no Masses dataset
    CHECK(p.u[i] == 1.5 + i);
    CHECK(p.rho[i] == 1.0);
    // GADGET's support radius 0.125 (1 + i mod 4) becomes h = support / 2 for the cubic spline.
    CHECK(p.h[i] == 0.0625 * (1 + i % 4));
    CHECK(p.omega[i] == 1.0);  // not in the file: the store's default
  }
  CHECK(meta.dimension == 3);
  CHECK(meta.num_part[0] == std::uint64_t(n));
  CHECK(meta.num_part[1] == 5);  // counted, not read
  CHECK(meta.box_hi == std::array<double, 3>{box, box, box});
  CHECK(meta.box_lo == std::array<double, 3>{0, 0, 0});
  CHECK(meta.engine.empty());

  // GADGET initial conditions often have no smoothing lengths: an error unless a start value is given.
  {
    namespace h5 = sph::io::h5;
    h5::Node root{h5::file_handle(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), file.string(), "open"),
                  file.string(), ""};
    REQUIRE(H5Ldelete(root.id(), "PartType0/SmoothingLength", H5P_DEFAULT) >= 0);
  }
  CHECK_THROWS_WITH(sph::io::read_snapshot<P>(file, nullptr, nullptr, {.kernel_support = 2}),
                    Catch::Contains("PartType0/SmoothingLengths") && Catch::Contains("missing dataset"));
  const P g = sph::io::read_snapshot<P>(file, nullptr, nullptr, {.kernel_support = 2, .missing_h = 0.04});
  CHECK(std::all_of(g.h.begin(), g.h.end(), [](double h) { return h == 0.04; }));
  write_gadget_ic(file, n, box, mass);

  // A SWIFT initial-condition file states h in SWIFT's convention (support = gamma_K h).
  const P q = sph::io::read_snapshot<P>(file, nullptr, nullptr, {.kernel_support = 2, .file_kernel_gamma = 1.825742});
  for (int i = 0; i < n; ++i) CHECK(q.h[i] == Approx(1.825742 * 0.125 * (1 + i % 4) / 2).epsilon(1e-7));
}

// Unit conversion (io/unit_conversion.hpp) against known values: a kpc, a km/s and a solar mass
// in cgs. A velocity unit of kpc / (kpc / (km/s)) is exactly 1 km/s = 1e5 cm/s, and a density of
// 1 M_sun / pc^3 is 6.770e-23 g/cm^3 (Binney & Tremaine 2008, appendix A).
TEST_CASE("unit conversion of a store: km/s, M_sun/kpc^3 and what has no unit", "[io]") {
  const double kpc = 3.0857e21, msun = 1.989e33;
  const sph::io::Units galactic{.mass = msun, .length = kpc, .time = kpc / 1e5}, cgs{};
  CHECK(sph::io::unit_factor({.L = 1, .t = -1}, galactic, cgs) == Approx(1e5).epsilon(1e-12));
  CHECK(sph::io::unit_factor({.L = 2, .t = -2}, galactic, cgs) == Approx(1e10).epsilon(1e-12));
  CHECK(sph::io::unit_factor({.M = 1, .L = -3}, galactic, cgs) == Approx(6.770e-32).epsilon(2e-3));
  CHECK(sph::io::unit_factor({.M = 1, .L = -3}, cgs, galactic) *
            sph::io::unit_factor({.M = 1, .L = -3}, galactic, cgs) ==
        Approx(1.0).epsilon(1e-14));

  using P = sph::Particles<3, double, everything>;
  P p(2);
  for (int i = 0; i < 2; ++i) {
    p.x.col(i) << 1.0 + i, 2.0, 3.0;
    p.v.col(i) << 0.5, -0.5, 0.0;
    p.m[i] = 2.0;
    p.h[i] = 0.25;
    p.u[i] = 4.0;
    p.omega[i] = 1.5;
    p.alpha[i] = 0.3;
    p.id[i] = 10 + i;
  }
  P q = p;
  sph::io::convert_units(q, galactic, cgs);
  for (int i = 0; i < 2; ++i) {
    CHECK(q.x(0, i) == Approx((1.0 + i) * kpc).epsilon(1e-14));
    CHECK(q.v(1, i) == Approx(-0.5e5).epsilon(1e-14));
    CHECK(q.m[i] == Approx(2.0 * msun).epsilon(1e-14));
    CHECK(q.h[i] == Approx(0.25 * kpc).epsilon(1e-14));
    CHECK(q.u[i] == Approx(4.0e10).epsilon(1e-14));
    CHECK(q.omega[i] == p.omega[i]);  // dimensionless: untouched
    CHECK(q.alpha[i] == p.alpha[i]);
    CHECK(q.id[i] == p.id[i]);
  }
  sph::io::SnapshotMeta meta;
  meta.box_hi = {1, 2, 4};
  meta.time = 3;
  sph::io::convert_units(meta, galactic, cgs);
  CHECK(meta.box_hi[2] == Approx(4 * kpc).epsilon(1e-14));
  CHECK(meta.time == Approx(3 * kpc / 1e5).epsilon(1e-14));
  CHECK(meta.units == cgs);
}

TEST_CASE("a file of a set is named BASE.K.hdf5 with K of one to seven digits", "[io]") {
  // GADGET's and SWIFT's naming of the files of one snapshot (docs/snapshot-format.md).
  using sph::io::detail::set_member_name;
  using Named = std::pair<std::string, long long>;
  CHECK(set_member_name("ics.0.hdf5") == Named{"ics", 0});
  CHECK(set_member_name("out/snap.v2.0012.hdf5") == Named{"out/snap.v2", 12});
  CHECK(set_member_name("a.1234567.hdf5") == Named{"a", 1234567});
  CHECK(set_member_name(".5.hdf5") == Named{"", 5});
  for (const char* single :
       {"ics.hdf5", "a.12345678.hdf5", "a..hdf5", "a5.hdf5", "a.5.hdf5.bak", "a.5.h5", "a.-1.hdf5"})
    CHECK(set_member_name(single) == Named{single, -1});
}

}  // namespace test_snapshot_io
