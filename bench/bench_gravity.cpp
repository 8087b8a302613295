// needs: cli
// Self-gravity benchmark (issue 15): the tree force of gravity/tree_gravity.hpp (build with the
// Morton order, upward pass, walk) against direct summation with the same softened law
// (gravity/direct.hpp), on the same particles: a Plummer sphere (Henon units) or a uniform
// sphere (R = M = 1), N particles, Plummer-equivalent softening --eps, the geometric criterion at
// each --theta, quadrupoles on (or --monopole). With --criterion relative, GADGET-2's relative
// criterion at each --alpha instead, with |a_old| from one untimed geometric evaluation at the
// first --theta (as a run has it from its previous step); that theta is the line's `theta`.
//
//   bench_gravity [--n 1e4,1e5,1e6] [--dist plummer,uniform-sphere] [--theta 0.5,0.7]
//                 [--criterion geometric,relative] [--alpha 0.001,0.0025]
//                 [--threads 1,2] [--sample 1000] [--eps 0.01] [--repeat 3] [--direct-max 2e5]
//                 [--write-particles PREFIX] [--local-ratio 0.2] [--group-size 128] [--outer-size 1024] [--single]
//                 [--simd AVX2]
//
// --write-particles PREFIX writes, per distribution and N, the particles, the sample and its
// exact accelerations to PREFIX_<dist>_<n>.bin, for a peer code timed on the same particles
// (bench/peer_pytreegrav.py reads it). Layout, little-endian: the 8 bytes "SPHGRAV1", then
// uint64 n, uint64 n_sample, float64 eps, float64 h (the kernel h of every particle; its
// support is 2 h), then float64 x[n], y[n], z[n], m[n], uint64 sample[n_sample], and float64
// ax[n_sample], ay[n_sample], az[n_sample] (direct summation, G = 1).
//
// Errors: |a_tree - a_direct| / |a_direct| on a random sample of --sample particles (direct
// summation at those particles only, over all N), percentiles 50, 99 and the maximum. Times: the
// best of --repeat runs, per particle. Direct summation is timed on the sample and scaled to
// per particle (N sources each), for N <= --direct-max. One JSON object per measurement and line,
// keys code (ours, direct), dist, n, theta, threads, us_per_particle, build_us_per_particle,
// walk_us_per_particle, err_p50, err_p99, err_max, bytes_per_particle, interactions_per_particle
// (cells_per_particle + particles_per_particle: multipole and pair interactions), criterion,
// alpha (relative only), local_ratio, group_size, outer_size (gravity/opening.hpp's parameters
// of the walk, single: --single sums cells and far particles in float; --local-ratio 0
// evaluates every accepted node at every target) and local_per_particle (nodes and particles
// gathered into local expansions, once per expansion), gravity_simd (the instruction set of the
// group sums, gravity/group_sums.hpp; --simd NAME caps it at the neighbour filter's NAME). Run
// it alone on the machine: the timings mean nothing on shared cores.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "build_info.hpp"
#include "common/command_line.hpp"
#include "sph/gravity/direct.hpp"
#include "sph/gravity/tree_gravity.hpp"
#include "sph/ics/spheres.hpp"
#include "sph/kernels/cubic_spline.hpp"

namespace {

using Kernel = sph::CubicSpline<3>;
using Law = sph::SoftenedGravity<Kernel>;
using clock_type = std::chrono::steady_clock;

template <class T>
std::vector<T> parse_list(const std::string& s) {
  std::vector<T> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(T(std::stod(item)));
  return out;
}
std::vector<std::string> parse_words(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

/// The instruction set the gravity sums run (gravity/group_sums.hpp).
const char* gravity_simd() {
#if defined(SPH_SIMD_DISPATCH)
  return sph::detail::gravity_simd_target();
#else
  return sph::detail::simd_target();  // static: the compiler flags' set, as for the filter
#endif
}

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  sph::examples::CommandLine cl{"tree gravity against direct summation", "bench_gravity"};
  std::string ns = "1e4", dists = "plummer,uniform-sphere", thetas = "0.5,0.7", threads_s = "1";
  std::string criteria = "geometric", alphas = "0.001,0.0025";
  std::size_t sample = 1000;
  double eps = 0.01, direct_max = 2e5;
  int repeat = 3;
  bool monopole = false;
  const sph::GravityParams<double> defaults;
  double local_ratio = defaults.local_ratio;
  bool single = defaults.single_precision_far_field;
  std::size_t group_size = defaults.group_size, outer_size = defaults.local_group_size;
  std::string write_prefix;
  cl.add("--n", ns, "particle counts, comma separated");
  cl.add("--dist", dists, "plummer, uniform-sphere");
  cl.add("--theta", thetas, "opening angles in (0, 1], comma separated");
  cl.add("--criterion", criteria, "geometric, relative (comma separated)");
  cl.add("--alpha", alphas, "tolerances of the relative criterion, comma separated");
  cl.add("--threads", threads_s, "thread counts, comma separated");
  cl.add("--sample", sample, "particles whose force error is measured").range(1, 1 << 30);
  cl.add("--eps", eps, "Plummer-equivalent softening").positive();
  cl.add("--repeat", repeat, "timed runs per measurement (the best is kept)").range(1, 1000);
  cl.add("--direct-max", direct_max, "largest N for which direct summation is timed");
  cl.flag("--monopole", monopole, "monopoles only (no quadrupoles)");
  cl.add("--local-ratio", local_ratio, "local expansions: |y|/|R| bound (0: none, every node at every target)")
      .range(0.0, 0.99);
  cl.flag("--single", single, "cells and far particles summed in single precision");
  cl.add("--group-size", group_size, "largest query group of the walk").range(1, 1 << 20);
  cl.add("--outer-size", outer_size,
         "largest outer node (one task of the walk, which goes down its boxes to the groups)")
      .range(1, 1 << 30);
  cl.add("--write-particles", write_prefix, "write particles, sample and exact forces to PREFIX_<dist>_<n>.bin");
  std::string simd;
  cl.add("--simd", simd,
         "instruction set of the neighbour filter, and at most that of the gravity sums (AVX3, AVX2, SSE4, ...; "
         "default: the best this CPU runs)");
  if (auto exit_code = cl.parse(argc, argv)) return *exit_code;
  if (!bench::choose_simd(simd, "bench_gravity")) return 2;
  std::printf("%s\n", bench::build_line().c_str());
  for (const auto& w : parse_words(dists))
    if (w != "plummer" && w != "uniform-sphere") {
      std::fprintf(stderr, "bench_gravity: error: --dist: unknown distribution '%s'\n", w.c_str());
      return 2;
    }
  for (const auto& w : parse_words(criteria))
    if (w != "geometric" && w != "relative") {
      std::fprintf(stderr, "bench_gravity: error: --criterion: unknown criterion '%s'\n", w.c_str());
      return 2;
    }
  std::vector<double> nlist, tlist, alist;
  std::vector<int> thlist;
  try {
    nlist = parse_list<double>(ns);
    tlist = parse_list<double>(thetas);
    alist = parse_list<double>(alphas);
    thlist = parse_list<int>(threads_s);
  } catch (const std::exception&) {
    std::fprintf(stderr, "bench_gravity: error: --n, --theta, --alpha and --threads take comma-separated numbers\n");
    return 2;
  }
  for (double th : tlist)
    if (!(th > 0 && th <= 1)) {
      std::fprintf(stderr, "bench_gravity: error: --theta %g must lie in (0, 1]\n", th);
      return 2;
    }
  for (double al : alist)
    if (!(al > 0 && std::isfinite(al))) {
      std::fprintf(stderr, "bench_gravity: error: --alpha %g must be positive and finite\n", al);
      return 2;
    }
  if (tlist.empty() || alist.empty()) {
    std::fprintf(stderr, "bench_gravity: error: --theta and --alpha need at least one value\n");
    return 2;
  }
  // The tree evaluations to time: (criterion, theta, alpha).
  struct Config {
    bool relative;
    double theta, alpha;
  };
  std::vector<Config> configs;
  for (const auto& w : parse_words(criteria)) {
    if (w == "geometric")
      for (double th : tlist) configs.push_back({false, th, 0});
    else
      for (double al : alist) configs.push_back({true, tlist.front(), al});
  }
  for (const auto& dist : parse_words(dists)) {
    for (double nd : nlist) {
      const auto n = std::size_t(nd);
      if (n < 2) {
        std::fprintf(stderr, "bench_gravity: error: --n %g must be at least 2\n", nd);
        return 2;
      }
      const auto pts = dist == "plummer" ? sph::ics::plummer_sphere(n, 1) : sph::ics::uniform_sphere(n, 1.0, 1.0, 1);
      sph::GravitySources<double> src;
      src.resize(n);
      src.x = pts.x;
      src.m = pts.m;
      for (std::size_t i = 0; i < n; ++i) {
        src.h[i] = Law::plummer_equivalent_h(eps);
        src.origin[i] = i;
      }
      // the sample and its exact forces: direct summation at the sampled particles only
      std::mt19937_64 rng(2);
      std::vector<std::size_t> idx(n);
      for (std::size_t i = 0; i < n; ++i) idx[i] = i;
      std::shuffle(idx.begin(), idx.end(), rng);
      idx.resize(std::min(sample, n));
      std::vector<Eigen::Vector3d> exact(idx.size());
      {
#pragma omp parallel for schedule(dynamic, 4)
        for (long long kk = 0; kk < static_cast<long long>(idx.size()); ++kk) {
          const auto k = static_cast<std::size_t>(kk);
          const std::size_t i = idx[k];
          Eigen::Vector3d a = Eigen::Vector3d::Zero();
          const double hii = 1 / src.h[i];
          for (std::size_t j = 0; j < n; ++j) {
            if (j == i) continue;
            const Eigen::Vector3d r = src.x.col(Eigen::Index(i)) - src.x.col(Eigen::Index(j));
            const double r2 = r.squaredNorm(), rr = std::sqrt(r2);
            double pi, fi, pj, fj;
            Law::pair(r2, rr, hii, pi, fi);
            Law::pair(r2, rr, 1 / src.h[j], pj, fj);
            a -= 0.5 * src.m[j] * (fi + fj) * r;
          }
          exact[k] = a;
        }
      }
      if (!write_prefix.empty()) {
        const std::string path = write_prefix + "_" + dist + "_" + std::to_string(n) + ".bin";
        std::FILE* f = std::fopen(path.c_str(), "wb");
        if (!f) {
          std::fprintf(stderr, "bench_gravity: error: --write-particles: cannot open '%s' for writing\n", path.c_str());
          return 2;
        }
        const std::uint64_t hdr[2] = {n, idx.size()};
        const double par[2] = {eps, Law::plummer_equivalent_h(eps)};
        bool ok = std::fwrite("SPHGRAV1", 1, 8, f) == 8 && std::fwrite(hdr, sizeof hdr, 1, f) == 1 &&
                  std::fwrite(par, sizeof par, 1, f) == 1;
        for (int d = 0; d < 3 && ok; ++d) {
          std::vector<double> xd(n);
          for (std::size_t i = 0; i < n; ++i) xd[i] = src.x(d, Eigen::Index(i));
          ok = std::fwrite(xd.data(), sizeof(double), n, f) == n;
        }
        ok = ok && std::fwrite(src.m.data(), sizeof(double), n, f) == n;
        std::vector<std::uint64_t> ids(idx.begin(), idx.end());
        ok = ok && std::fwrite(ids.data(), sizeof(std::uint64_t), ids.size(), f) == ids.size();
        for (int d = 0; d < 3 && ok; ++d) {
          std::vector<double> ad(exact.size());
          for (std::size_t k = 0; k < exact.size(); ++k) ad[k] = exact[k][d];
          ok = std::fwrite(ad.data(), sizeof(double), ad.size(), f) == ad.size();
        }
        if (std::fclose(f) != 0 || !ok) {
          std::remove(path.c_str());
          std::fprintf(stderr, "bench_gravity: error: --write-particles: writing '%s' failed\n", path.c_str());
          return 2;
        }
        std::fprintf(stderr, "bench_gravity: wrote %s\n", path.c_str());
      }
      for (int th : thlist) {
#ifdef _OPENMP
        omp_set_num_threads(std::max(1, th));
#endif
        if (double(n) <= direct_max) {
          // time direct summation at these threads on the sample, scaled to per particle
          const auto t0 = clock_type::now();
          double sink = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : sink)
          for (long long kk = 0; kk < static_cast<long long>(idx.size()); ++kk) {
            const std::size_t i = idx[static_cast<std::size_t>(kk)];
            const double hii = 1 / src.h[i];
            double ax = 0;
            for (std::size_t j = 0; j < n; ++j) {
              if (j == i) continue;
              const Eigen::Vector3d r = src.x.col(Eigen::Index(i)) - src.x.col(Eigen::Index(j));
              const double r2 = r.squaredNorm(), rr = std::sqrt(r2);
              double pi, fi, pj, fj;
              Law::pair(r2, rr, hii, pi, fi);
              Law::pair(r2, rr, 1 / src.h[j], pj, fj);
              ax -= 0.5 * src.m[j] * (fi + fj) * r[0];
            }
            sink += ax;
          }
          const double t = seconds_since(t0);
          std::printf(
              "{\"code\": \"direct\", \"dist\": \"%s\", \"n\": %zu, \"theta\": 0, \"threads\": %d, "
              "\"us_per_particle\": %.6g, \"err_p50\": 0, \"err_p99\": 0, \"err_max\": 0, \"bytes_per_particle\": "
              "%.6g, "
              "\"checksum\": %.3g}\n",
              dist.c_str(), n, th, 1e6 * t / double(idx.size()), double(5 * sizeof(double) + sizeof(std::size_t)),
              sink);
        }
        for (const Config& cf : configs) {
          const double theta = cf.theta;
          sph::GravityParams<double> prm;
          prm.theta = theta;
          prm.quadrupole = !monopole;
          prm.local_ratio = local_ratio;
          prm.group_size = group_size;
          prm.local_group_size = outer_size;
          prm.single_precision_far_field = single;
          std::vector<double> a_old;
          if (cf.relative) {
            sph::TreeGravity<Kernel> tg(prm);
            tg.build(src);
            const auto first = tg.compute();
            a_old.resize(n);
            for (std::size_t i = 0; i < n; ++i) a_old[i] = first.a.col(Eigen::Index(i)).norm();
            prm.criterion = sph::OpeningCriterion::relative;
            prm.alpha = cf.alpha;
          }
          double best = 1e300, best_build = 0, best_walk = 0;
          sph::GravityField<double> field;
          sph::GravityWalkCounts counts;
          std::size_t bytes = 0;
          for (int r = 0; r < repeat; ++r) {
            sph::TreeGravity<Kernel> tg(prm);
            const auto t0 = clock_type::now();
            tg.build(src);
            const double tb = seconds_since(t0);
            const auto t1 = clock_type::now();
            field = tg.compute(a_old, &counts);
            const double tw = seconds_since(t1);
            if (tb + tw < best) {
              best = tb + tw;
              best_build = tb;
              best_walk = tw;
            }
            bytes = tg.bytes();
          }
          std::vector<double> err(idx.size());
          for (std::size_t k = 0; k < idx.size(); ++k)
            err[k] = (field.a.col(Eigen::Index(idx[k])) - exact[k]).norm() / exact[k].norm();
          std::sort(err.begin(), err.end());
          const auto q = [&](double f) { return err[std::min(err.size() - 1, std::size_t(f * double(err.size())))]; };
          std::printf(
              "{\"code\": \"ours\", \"dist\": \"%s\", \"n\": %zu, \"theta\": %g, \"threads\": %d, \"quadrupole\": %s, "
              "\"single\": %s, \"local_ratio\": %g, \"group_size\": %zu, \"outer_size\": %zu, \"local_per_particle\": "
              "%.6g, "
              "\"us_per_particle\": %.6g, \"build_us_per_particle\": %.6g, \"walk_us_per_particle\": %.6g, "
              "\"err_p50\": %.4g, \"err_p99\": %.4g, \"err_max\": %.4g, \"bytes_per_particle\": %.6g, "
              "\"interactions_per_particle\": %.6g, \"cells_per_particle\": %.6g, \"particles_per_particle\": %.6g, "
              "\"criterion\": \"%s\"%s, \"gravity_simd\": \"%s\"}\n",
              dist.c_str(), n, theta, th, monopole ? "false" : "true", single ? "true" : "false", local_ratio,
              group_size, outer_size, double(counts.local) / double(n), 1e6 * best / double(n),
              1e6 * best_build / double(n), 1e6 * best_walk / double(n), q(0.5), q(0.99), err.back(),
              double(bytes) / double(n), double(counts.multipole + counts.direct) / double(n),
              double(counts.multipole) / double(n), double(counts.direct) / double(n),
              cf.relative ? "relative" : "geometric",
              cf.relative ? (", \"alpha\": " + std::to_string(cf.alpha)).c_str() : "", gravity_simd());
          std::fflush(stdout);
        }
      }
    }
  }
  return 0;
}
