// needs: cli
// A shock tube on a 1-D grid with one of the reference schemes (sph/grid), against the exact
// Riemann solution (Toro 2009, ch. 4): prints the L1 errors of rho, v, p over -0.4 <= x <= 0.4
// (interface at x = 0, domain [-0.5, 0.5]) and one JSON line for scripts.
//
//   shock_tube_grid --scheme godunov --cells 400            Sod (1978) at t = 0.2
//   shock_tube_grid --scheme lax-wendroff --viscosity 0     the bare scheme, oscillating
//   shock_tube_grid --left 1,0,1000 --right 1,0,0.01 --t-end 0.012    Toro's test 3
//
// Bad command-line input exits with status 2 and one line naming the flag; a run that goes
// unstable exits with status 3 and the scheme's diagnosis.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include "common/cli.hpp"
#include "sph/reference/analytic/l1.hpp"
#include "sph/reference/analytic/riemann.hpp"
#include "sph/reference/grid/godunov.hpp"
#include "sph/reference/grid/lax_wendroff.hpp"
#include "sph/reference/grid/operator_split.hpp"

namespace {

constexpr double x0 = 0, domain_lo = -0.5, domain_hi = 0.5, window_lo = -0.4, window_hi = 0.4;

int fail(const std::string& flag, const std::string& what) {
  std::fprintf(stderr, "shock_tube_grid: error: %s: %s\n", flag.c_str(), what.c_str());
  return sph::examples::bad_input;
}

// Run `scheme` to t_end; returns the final state and fills steps and the Courant number used.
template <class Scheme>
sph::grid::State run(Scheme scheme, double t_end, long long* steps, double* cfl) {
  scheme.advance_to(t_end);
  *steps = static_cast<long long>(scheme.steps());
  *cfl = scheme.control().fixed_dt > 0 ? scheme.max_courant() : scheme.control().cfl;
  return scheme.state();
}

}  // namespace

int main(int argc, char** argv) {
  sph::examples::CommandLine cl{
      "Shock tube on a 1-D grid (Lax-Wendroff, operator split, MUSCL-Hancock Godunov) "
      "against the exact Riemann solution",
      "shock_tube_grid"};
  std::string scheme_name = "godunov", left_text = "1,0,1", right_text = "0.125,0,0.1";
  std::string flux_name = "hllc", limiter_name = "van-leer", boundary_name = "transmissive";
  std::string profile_path;
  long long cells = 400;
  double cfl = 0, t_end = 0.2, gamma = 1.4, fixed_dt = 0;
  std::optional<double> viscosity;
  cl.add("--scheme", scheme_name, "lax-wendroff | operator-split | godunov")
      .choices({"lax-wendroff", "operator-split", "godunov"})
      .show_default();
  cl.add("--cells", cells, "number of cells on [-0.5, 0.5]").show_default();
  cl.add("--cfl", cfl,
         "Courant number (|v| + c) dt/dx, 0 < C < 1 (default: the scheme's, 0.8 for "
         "lax-wendroff and godunov, 0.4 for operator-split)");
  cl.add("--dt", fixed_dt, "force this fixed time step (stability studies; ignores --cfl)");
  cl.add("--t-end", t_end, "end time").show_default();
  cl.add("--gamma", gamma, "adiabatic index").show_default();
  cl.add("--left", left_text, "left state RHO,V,P").show_default();
  cl.add("--right", right_text, "right state RHO,V,P").show_default();
  cl.add("--viscosity", viscosity,
         "artificial viscosity coefficient: Lapidus nu for lax-wendroff (default 1), "
         "von Neumann-Richtmyer C for operator-split (default 2); 0 switches it off");
  cl.add("--flux", flux_name, "godunov's Riemann flux: hllc | exact").choices({"hllc", "exact"}).show_default();
  cl.add("--limiter", limiter_name, "godunov's slope limiter: minmod | van-leer | mc | none")
      .choices({"minmod", "van-leer", "mc", "none"})
      .show_default();
  cl.add("--boundary", boundary_name, "both ends: transmissive | reflective")
      .choices({"transmissive", "reflective"})
      .show_default();
  cl.add("--profile", profile_path, "write x, rho, v, p and the exact rho, v, p per cell to this file");
  if (auto exit_code = cl.parse(argc, argv)) return *exit_code;

  // Checks the parser cannot express, each naming its flag.
  if (cells < 1) return fail("--cells", "must be a positive number of cells, got " + std::to_string(cells));
  if (!(t_end > 0) || !std::isfinite(t_end)) return fail("--t-end", "must be > 0");
  if (!(gamma > 1) || !std::isfinite(gamma)) return fail("--gamma", "must be > 1");
  if (!(fixed_dt >= 0) || !std::isfinite(fixed_dt)) return fail("--dt", "must be > 0");
  if (cl.given("--cfl") && fixed_dt == 0 && !(cfl > 0 && cfl < 1)) return fail("--cfl", "must satisfy 0 < cfl < 1");
  if (viscosity && (!(*viscosity >= 0) || !std::isfinite(*viscosity)))
    return fail("--viscosity", "must be finite and >= 0");
  if (viscosity && scheme_name == "godunov")
    return fail("--viscosity", "the godunov scheme has no artificial viscosity");
  sph::analytic::Primitive left{}, right{};
  try {
    left = sph::examples::parse_state("--left", left_text);
    right = sph::examples::parse_state("--right", right_text);
  } catch (const sph::examples::FlagValueError& e) {
    std::fprintf(stderr, "shock_tube_grid: error: %s\n", e.what());
    return sph::examples::bad_input;
  }
  if (!(left.p > 0)) return fail("--left", "a grid scheme needs pressure > 0");
  if (!(right.p > 0)) return fail("--right", "a grid scheme needs pressure > 0");

  using namespace sph::grid;
  const Grid grid{domain_lo, domain_hi, static_cast<sph::Index>(cells)};
  const Boundary b = boundary_from_string(boundary_name);
  const Boundaries bc{b, b};
  StepControl control;
  control.cfl = cfl;
  control.fixed_dt = fixed_dt;
  control.growth_limit = std::numeric_limits<double>::infinity();  // NaN and p <= 0 still stop it

  const auto start = std::chrono::steady_clock::now();
  State final_state;
  long long steps = 0;
  double nu = 0, cfl_used = 0;
  try {
    const State initial = riemann_state(left, right, x0, grid, gamma);
    if (scheme_name == "lax-wendroff") {
      nu = viscosity.value_or(LaxWendroff::default_viscosity);
      final_state = run(LaxWendroff(initial, bc, control, nu), t_end, &steps, &cfl_used);
    } else if (scheme_name == "operator-split") {
      nu = viscosity.value_or(OperatorSplit::default_viscosity);
      final_state = run(OperatorSplit(initial, bc, control, nu), t_end, &steps, &cfl_used);
    } else {
      final_state =
          run(Godunov(initial, bc, control, riemann_flux_from_string(flux_name), limiter_from_string(limiter_name)),
              t_end, &steps, &cfl_used);
    }
  } catch (const sph::InstabilityError& e) {
    std::fprintf(stderr, "shock_tube_grid: unstable: %s\n", e.what());
    return 3;
  } catch (const sph::InputError& e) {
    std::fprintf(stderr, "shock_tube_grid: error: %s\n", e.what());
    return sph::examples::bad_input;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const sph::analytic::ExactRiemann exact(left, right, gamma);
  const auto x = final_state.centres();
  const auto rho = final_state.density(), v = final_state.velocity(), p = final_state.pressure();
  if (b == Boundary::reflective)
    std::fprintf(stderr,
                 "shock_tube_grid: note: reflective ends; the exact solution holds only "
                 "until the first wave reaches a wall\n");
  const auto e = sph::analytic::riemann_l1(x, rho, v, p, exact, t_end, x0, window_lo, window_hi);

  if (!profile_path.empty()) {
    std::ofstream out(profile_path);
    if (!out) return fail("--profile", "cannot write '" + profile_path + "'");
    out << "# x rho v p rho_exact v_exact p_exact\n";
    out.precision(10);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto s = exact.at(x[i], t_end, x0);
      out << x[i] << ' ' << rho[i] << ' ' << v[i] << ' ' << p[i] << ' ' << s.rho << ' ' << s.v << ' ' << s.p << '\n';
    }
  }

  std::printf("scheme %s, %lld cells, t = %g, %lld steps, %.3g s\n", scheme_name.c_str(), cells, t_end, steps, wall);
  std::printf("  L1 over %g <= x <= %g (%zu cells)\n", window_lo, window_hi, e.n);
  std::printf("  %-4s %12.5e\n  %-4s %12.5e\n  %-4s %12.5e\n", "rho", e.rho, "v", e.v, "p", e.p);
  std::printf(
      "{\"scheme\": \"%s\", \"n\": %lld, \"t\": %.17g, \"L1_rho\": %.6e, \"L1_v\": %.6e, "
      "\"L1_p\": %.6e, \"wall_s\": %.6g, \"steps\": %lld, \"cfl\": %g, \"dt\": %g, "
      "\"viscosity\": %g, \"gamma\": %g, \"flux\": \"%s\", \"limiter\": \"%s\"}\n",
      scheme_name.c_str(), cells, t_end, e.rho, e.v, e.p, wall, steps, cfl_used, fixed_dt, nu, gamma,
      scheme_name == "godunov" ? flux_name.c_str() : "", scheme_name == "godunov" ? limiter_name.c_str() : "");
  return 0;
}
