// needs: cli nanoflann
// Neighbour search benchmark (issue 3): the octree (tree/octree.hpp) against nanoflann's KD-tree
// radius search and a sorted cell-linked list, on the same particles, the same gather query
// |r_ij| < 2 h_i and the same per-pair work (a neighbour count and a sum of r^2 per particle,
// as a density loop would accumulate), in one run so that the ratios are meaningful.
//
//   bench_neighbours [--n 1e4,1e5,1e6] [--dist uniform,plummer] [--threads 1,2] [--neighbours 57]
//                    [--codes ours,nanoflann,nanoflann-random,cell-list,ours-symmetric]
//
// Codes: ours (Octree::for_all, gather); nanoflann (KD-tree, queries and points in our Morton
// order); nanoflann-random (the same, in random order: what a user without a curve gets);
// cell-list (cells >= the median search radius, particles counting-sorted by cell); and
// ours-symmetric (Octree::for_all with |r_ij| < 2 max(h_i, h_j), the force-loop query; it finds
// more pairs, so only its pair rate compares).
// Prints a table per (distribution, N, threads) and one JSON object per measurement and line
// (keys: code, dist, n, threads, build_s, query_s, pairs, pairs_per_s, pairs_per_s_per_core,
// bytes_per_particle, ...; for ours also the rebuild's phases and build_two_calls_s, the rebuild
// as order_along_curve followed by Octree::build(x, h, box)). Run it alone on the machine (flock /tmp/sph-bench.lock
// ...).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <nanoflann.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "build_info.hpp"
#include "common/command_line.hpp"
#include "sph/core/particles.hpp"
#include "sph/tree/curve_order.hpp"
#include "sph/tree/octree.hpp"

namespace {

using Store = sph::Particles<3, double>;  // the fields an adiabatic hydro run stores
using Vec3 = sph::Vec<3>;
constexpr double support = 2.0;  // cubic spline: neighbours within 2 h

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
// Processor time of the whole process (all threads), which excludes time other processes took.
double cpu_now() { return double(std::clock()) / CLOCKS_PER_SEC; }

void set_threads(int t) {
#ifdef _OPENMP
  omp_set_num_threads(t);
#else
  (void)t;
#endif
}

// Minimum wall time of fn over repeats (the machine is shared: the minimum is the run least
// disturbed): at least three runs unless one takes over 3 s, then until 3 s are spent or twenty
// runs are done.
template <class Fn>
double best_time(Fn&& fn) {
  double best = 1e300, spent = 0;
  for (int r = 0; r < 20; ++r) {
    const double t0 = now();
    fn();
    const double t = now() - t0;
    best = std::min(best, t);
    spent += t;
    if ((r == 0 && t > 3.0) || (r >= 2 && spent > 3.0)) break;
  }
  return best;
}

// ---- particle sets -----------------------------------------------------------------------------

struct Setup {
  std::string dist;
  Store p;  // in random order
  sph::Box<3> box;
};

// h so that a sphere of radius 2 h holds `ngb` particles at number density n.
double h_for(double ngb, double n) { return std::cbrt(3 * ngb / (4 * std::numbers::pi * n)) / support; }

Setup uniform(std::size_t n, double ngb, std::uint64_t seed) {
  Setup s{"uniform", Store(n), {}};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) s.p.x(d, Eigen::Index(i)) = u(rng);
    s.p.m[i] = 1.0 / double(n);
    s.p.h[i] = h_for(ngb, double(n));
  }
  return s;
}

// Plummer sphere of scale a = 1, truncated at the radius where the density has fallen by 1e6,
// (1 + r^2)^(5/2) = 1e6, i.e. r = 15.8; h from the analytic density (Plummer 1911, MNRAS 71, 460):
//   n(r) = 3 N / (4 pi) (1 + r^2)^(-5/2),  M(<r)/M = r^3 / (1 + r^2)^(3/2).
Setup plummer(std::size_t n, double ngb, std::uint64_t seed) {
  Setup s{"plummer", Store(n), {}};
  const double rmax = std::sqrt(std::pow(1e6, 0.4) - 1);
  const double inside = std::pow(rmax, 3) / std::pow(1 + rmax * rmax, 1.5);
  s.box.lo = Vec3::Constant(-16);
  s.box.hi = Vec3::Constant(16);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 1 / std::sqrt(std::pow(u(rng) * inside, -2.0 / 3.0) - 1);
    Vec3 dir(g(rng), g(rng), g(rng));
    s.p.x.col(Eigen::Index(i)) = r * dir.normalized();
    s.p.m[i] = 1.0 / double(n);
    s.p.h[i] = h_for(ngb, 3 * double(n) / inside / (4 * std::numbers::pi) * std::pow(1 + r * r, -2.5));
  }
  return s;
}

// Scale every h so that the gather sphere holds about `ngb` particles (the way SPH codes fix
// h): h_i <- h_i (ngb / N_i)^(1/3), four times, from the analytic-density guess. Returns the
// set in random order again.
void calibrate_h(Setup& s, double ngb, std::uint64_t seed) {
  Store p = s.p;
  sph::Octree<3> tree;
  tree.build(p, s.box);
  std::vector<double> count(p.size());
  for (int it = 0; it < 4; ++it) {
    std::fill(count.begin(), count.end(), 0.0);
    tree.for_all(support, sph::Query::gather, [&](sph::Index i, sph::Index, const Vec3&, double) { count[i] += 1; });
    for (std::size_t i = 0; i < p.size(); ++i) p.h[i] *= std::cbrt(ngb / count[i]);
    tree.refit_h(p.h);
  }
  std::vector<std::size_t> perm(p.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  p.permute(perm);
  s.p = std::move(p);
}

// ---- the work done per pair, the same for every code -------------------------------------------

struct Sums {
  std::vector<std::uint32_t> count;
  std::vector<double> r2;
  explicit Sums(std::size_t n) : count(n, 0), r2(n, 0.0) {}
  void clear() {
    std::fill(count.begin(), count.end(), 0u);
    std::fill(r2.begin(), r2.end(), 0.0);
  }
  std::size_t pairs() const { return std::accumulate(count.begin(), count.end(), std::size_t(0)); }
};

// ---- nanoflann ---------------------------------------------------------------------------------

struct Cloud {  // nanoflann dataset adaptor over a D x N Eigen matrix
  const sph::VecArray<3>& x;
  std::size_t kdtree_get_point_count() const { return std::size_t(x.cols()); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return x(Eigen::Index(d), Eigen::Index(i)); }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using KDTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, std::uint32_t>;

// Result set that does the per-pair work at once instead of storing the matches.
struct Visit {
  double radius2;
  std::size_t i;
  Sums* sums;
  bool addPoint(double r2, std::uint32_t) {
    if (r2 < radius2) {
      ++sums->count[i];
      sums->r2[i] += r2;
    }
    return true;
  }
  double worstDist() const { return radius2; }
  bool full() const { return true; }
};

// ---- a sorted cell-linked list -----------------------------------------------------------------
// Particles counting-sorted by cell (x fastest), cells at least the median search radius wide
// (and no more than 8 N of them); a query scans the cells that overlap the cube around its
// sphere, one contiguous run of particles per (y, z) row of cells.
class CellList {
 public:
  void build(const Store& p, const sph::Box<3>& box) {
    const std::size_t n = p.size();
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = support * p.h[i];
    std::vector<double> sorted_r = r;
    std::nth_element(sorted_r.begin(), sorted_r.begin() + std::ptrdiff_t(n / 2), sorted_r.end());
    const Vec3 L = box.length();
    const double c = std::max(sorted_r[n / 2], std::cbrt(L.prod() / (8.0 * double(n))));
    lo_ = box.lo;
    for (int d = 0; d < 3; ++d) {
      nc_[d] = std::max(1, int(L[d] / c));
      inv_w_[d] = nc_[d] / L[d];
    }
    const std::size_t ncell = std::size_t(nc_[0]) * std::size_t(nc_[1]) * std::size_t(nc_[2]);
    std::vector<std::uint32_t> cell(n);
    start_.assign(ncell + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      cell[i] = std::uint32_t(index(coord(p.x.col(Eigen::Index(i)))));
      ++start_[cell[i] + 1];
    }
    for (std::size_t k = 0; k < ncell; ++k) start_[k + 1] += start_[k];
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (auto& v : {&x_, &y_, &z_, &r_}) v->resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t k = fill[cell[i]]++;
      x_[k] = p.x(0, Eigen::Index(i));
      y_[k] = p.x(1, Eigen::Index(i));
      z_[k] = p.x(2, Eigen::Index(i));
      r_[k] = r[i];
    }
  }
  template <class F>
  void for_all(F&& f) const {
    const auto n = static_cast<long long>(x_.size());
#pragma omp parallel for schedule(dynamic, 256)
    for (long long ii = 0; ii < n; ++ii) {
      const auto i = std::size_t(ii);
      const double xi = x_[i], yi = y_[i], zi = z_[i], ri = r_[i], r2max = ri * ri;
      const auto a = coord(Vec3(xi - ri, yi - ri, zi - ri)), b = coord(Vec3(xi + ri, yi + ri, zi + ri));
      for (int cz = a[2]; cz <= b[2]; ++cz)
        for (int cy = a[1]; cy <= b[1]; ++cy) {
          const std::size_t row = (std::size_t(cz) * std::size_t(nc_[1]) + std::size_t(cy)) * std::size_t(nc_[0]);
          for (std::uint32_t j = start_[row + std::size_t(a[0])]; j < start_[row + std::size_t(b[0]) + 1]; ++j) {
            const double dx = xi - x_[j], dy = yi - y_[j], dz = zi - z_[j];
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 < r2max) f(i, std::size_t(j), r2);
          }
        }
    }
  }
  std::size_t bytes_index() const { return start_.capacity() * sizeof(std::uint32_t); }
  std::size_t bytes_total() const { return bytes_index() + 4 * x_.capacity() * sizeof(double); }

 private:
  std::array<int, 3> coord(const Vec3& x) const {
    std::array<int, 3> c;
    for (int d = 0; d < 3; ++d) c[d] = std::clamp(int(std::floor((x[d] - lo_[d]) * inv_w_[d])), 0, nc_[d] - 1);
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (std::size_t(c[2]) * std::size_t(nc_[1]) + std::size_t(c[1])) * std::size_t(nc_[0]) + std::size_t(c[0]);
  }
  Vec3 lo_;
  std::array<int, 3> nc_{};
  std::array<double, 3> inv_w_{};
  std::vector<std::uint32_t> start_;
  std::vector<double> x_, y_, z_, r_;
};

// ---- measurements --------------------------------------------------------------------------------

struct Row {
  std::string code, dist;
  std::size_t n = 0;
  int threads = 1;
  double build_s = 0, query_s = 0, cpu_s = 0;  // cpu_s: processor time of the query, all threads
  std::size_t pairs = 0;
  double bytes_per_particle = 0, bytes_total_per_particle = 0;
  std::string extra;  // more JSON members, already formatted
  double pairs_per_s() const { return double(pairs) / query_s; }
  /// Per core from processor time: what the query costs where other processes take turns.
  double pairs_per_cpu_s() const { return double(pairs) / cpu_s; }
};

void print_json(const Row& r) {
  std::printf(
      "{\"code\": \"%s\", \"dist\": \"%s\", \"n\": %zu, \"threads\": %d, \"build_s\": %.6g, \"query_s\": %.6g, "
      "\"cpu_s\": %.6g, \"pairs\": %zu, \"neighbours_mean\": %.4g, \"pairs_per_s\": %.6g, "
      "\"pairs_per_s_per_core\": %.6g, \"pairs_per_cpu_s\": %.6g, \"ns_per_pair_per_core\": %.4g, "
      "\"bytes_per_particle\": %.4g, \"bytes_total_per_particle\": %.4g, %s%s}\n",
      r.code.c_str(), r.dist.c_str(), r.n, r.threads, r.build_s, r.query_s, r.cpu_s, r.pairs,
      double(r.pairs) / double(r.n), r.pairs_per_s(), r.pairs_per_s() / r.threads, r.pairs_per_cpu_s(),
      1e9 * r.query_s * r.threads / double(r.pairs), r.bytes_per_particle, r.bytes_total_per_particle,
      bench::build_json_members().c_str(), r.extra.c_str());
}

// One code under test: how to run its query once, and the best time seen.
struct Code {
  Row row;
  std::function<void()> query;
  bool same_query = true;  // finds the same pairs as ours (false: the symmetric query)
  double best = 1e300, best_cpu = 1e300;
  int runs = 0;
};

std::vector<Row> run(const Setup& s, const std::vector<int>& thread_counts, const std::vector<std::string>& codes,
                     std::size_t bucket, std::size_t group, std::size_t leaf, std::uint64_t seed) {
  std::vector<Row> rows;
  const std::size_t n = s.p.size();
  const auto wants = [&](const char* c) { return std::find(codes.begin(), codes.end(), c) != codes.end(); };
  // Ours: the first build from the random order; the store is then in tree order and shared by
  // every code. The per-step rebuild is timed per thread count below, on a copy.
  sph::Octree<3> tree(bucket, group);
  Store sorted = s.p;
  const double t0 = now();
  tree.build(sorted, s.box);
  const double build_first = now() - t0;
  std::mt19937_64 rng(seed);
  // The rebuild after a drift of 0.02 h (most particles keep their cell, some swap), which is
  // what the engine pays every step: best of five, with its phases.
  const auto time_rebuild = [&](sph::Octree<3>::BuildTimings& phases) {
    Store moving = sorted;
    sph::Octree<3> t2(bucket, group);
    t2.build(moving, s.box);
    std::normal_distribution<double> g(0, 1);
    double best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
      for (std::size_t i = 0; i < n; ++i)
        for (int d = 0; d < 3; ++d) {
          double& x = moving.x(d, Eigen::Index(i));
          x = std::clamp(x + 0.02 * moving.h[i] * g(rng), s.box.lo[d], s.box.hi[d]);
        }
      const double t1 = now();
      t2.build(moving, s.box);
      const double t = now() - t1;
      if (t < best) {
        best = t;
        phases = t2.timings();
      }
    }
    return best;
  };
  // The same rebuild as the engine's two calls: order_along_curve, then build(x, h, box), which
  // computes the keys once more to check the order.
  const auto time_rebuild_two_calls = [&] {
    Store moving = sorted;
    sph::Octree<3> t2(bucket, group);
    t2.build(moving, s.box);
    std::normal_distribution<double> g(0, 1);
    double best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
      for (std::size_t i = 0; i < n; ++i)
        for (int d = 0; d < 3; ++d) {
          double& x = moving.x(d, Eigen::Index(i));
          x = std::clamp(x + 0.02 * moving.h[i] * g(rng), s.box.lo[d], s.box.hi[d]);
        }
      const double t1 = now();
      sph::order_along_curve(moving, s.box);
      t2.build(moving.x, moving.h, s.box);
      best = std::min(best, now() - t1);
    }
    return best;
  };
  Store shuffled = sorted;  // the same positions in random order, for nanoflann-random
  {
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    shuffled.permute(perm);
  }
  Sums sums(n);
  const auto count_pair = [&sums](std::size_t i, double r2) {
    ++sums.count[i];
    sums.r2[i] += r2;
  };

  // Build every code's index once (the builds are timed here), then time the queries.
  std::vector<Code> list;
  if (wants("ours")) {
    Code c;
    c.row.code = "ours";
    c.row.bytes_per_particle = double(tree.bytes_of_tree()) / double(n);
    c.row.bytes_total_per_particle = double(tree.bytes_total()) / double(n);
    c.row.extra = sph::message(", \"build_first_s\": ", build_first, ", \"bucket\": ", tree.bucket_size(),
                               ", \"group\": ", tree.group_size(), ", \"nodes\": ", tree.nodes().size(),
                               ", \"leaves\": ", tree.leaf_count());
    c.query = [&] {
      tree.for_all(support, sph::Query::gather,
                   [&](sph::Index i, sph::Index, const Vec3&, double r2) { count_pair(i, r2); });
    };
    list.push_back(std::move(c));
  }
  const Cloud sorted_cloud{sorted.x}, shuffled_cloud{shuffled.x};
  std::vector<std::unique_ptr<KDTree>> kds;
  for (const bool sfc_order : {true, false}) {
    if (!wants(sfc_order ? "nanoflann" : "nanoflann-random")) continue;
    const Store& st = sfc_order ? sorted : shuffled;
    Code c;
    c.row.code = sfc_order ? "nanoflann" : "nanoflann-random";
    const double tb = now();
    kds.push_back(std::make_unique<KDTree>(3, sfc_order ? sorted_cloud : shuffled_cloud,
                                           nanoflann::KDTreeSingleIndexAdaptorParams(leaf)));
    c.row.build_s = now() - tb;
    KDTree& kd = *kds.back();
    c.row.bytes_per_particle = c.row.bytes_total_per_particle = double(kd.usedMemory(kd)) / double(n);
    c.row.extra = sph::message(", \"leaf_size\": ", leaf, ", \"query_order\": \"", sfc_order ? "sfc" : "random", "\"");
    c.query = [&st, &kd, &sums] {
      const auto nn = static_cast<long long>(st.size());
#pragma omp parallel for schedule(dynamic, 256)
      for (long long ii = 0; ii < nn; ++ii) {
        const auto i = std::size_t(ii);
        const double rad = support * st.h[i];
        const double q[3] = {st.x(0, ii), st.x(1, ii), st.x(2, ii)};
        Visit v{rad * rad, i, &sums};
        kd.findNeighbors(v, q, nanoflann::SearchParams());
      }
    };
    list.push_back(std::move(c));
  }
  CellList cl;
  if (wants("cell-list")) {
    Code c;
    c.row.code = "cell-list";
    c.row.build_s = best_time([&] { cl.build(sorted, s.box); });
    c.row.bytes_per_particle = double(cl.bytes_index()) / double(n);
    c.row.bytes_total_per_particle = double(cl.bytes_total()) / double(n);
    c.query = [&] { cl.for_all([&](std::size_t i, std::size_t, double r2) { count_pair(i, r2); }); };
    list.push_back(std::move(c));
  }
  if (wants("ours-symmetric")) {  // the force-loop query |r_ij| < 2 max(h_i, h_j): more pairs
    Code c;
    c.row.code = "ours-symmetric";
    c.row.bytes_per_particle = double(tree.bytes_of_tree()) / double(n);
    c.row.bytes_total_per_particle = double(tree.bytes_total()) / double(n);
    c.same_query = false;
    c.query = [&] {
      tree.for_all(support, sph::Query::symmetric,
                   [&](sph::Index i, sph::Index, const Vec3&, double r2) { count_pair(i, r2); });
    };
    list.push_back(std::move(c));
  }

  for (const int t : thread_counts) {
    set_threads(t);
    sph::Octree<3>::BuildTimings phases;
    const double build_step = time_rebuild(phases);
    const double build_two_calls = time_rebuild_two_calls();
    const std::string build_phases = sph::message(", \"keys_s\": ", phases.keys_s, ", \"sort_s\": ", phases.sort_s,
                                                  ", \"permute_s\": ", phases.permute_s,
                                                  ", \"tree_s\": ", phases.tree_s,
                                                  ", \"build_two_calls_s\": ", build_two_calls);
    // Interleaved repetitions, so that a disturbance of the shared machine hits every code alike;
    // the minimum over repetitions is kept. Three rounds at least, then until 10 s are spent or
    // ten rounds are done; a code whose query takes over 3 s runs once.
    for (auto& c : list) c.best = c.best_cpu = 1e300, c.runs = 0;
    double spent = 0;
    for (int round = 0; round < 10 && (round < 3 || spent < 10.0); ++round) {
      for (auto& c : list) {
        if (c.runs > 0 && c.best > 3.0) continue;
        sums.clear();
        const double w0 = now(), c0 = cpu_now();
        c.query();
        const double w = now() - w0, cpu = cpu_now() - c0;
        spent += w;
        c.best = std::min(c.best, w);
        c.best_cpu = std::min(c.best_cpu, cpu);
        c.row.pairs = sums.pairs();
        ++c.runs;
      }
    }
    std::size_t reference_pairs = 0;
    for (auto& c : list) {
      Row r = c.row;
      r.dist = s.dist;
      r.n = n;
      r.threads = t;
      r.query_s = c.best;
      r.cpu_s = c.best_cpu;
      if (r.code == "ours" || r.code == "ours-symmetric") {
        r.build_s = build_step;
        r.extra += build_phases;
      }
      r.extra += sph::message(", \"runs\": ", c.runs);
      if (c.same_query && reference_pairs == 0) reference_pairs = r.pairs;
      if (c.same_query && r.pairs != reference_pairs)
        std::printf("# WARNING: %s found %zu pairs, ours %zu\n", r.code.c_str(), r.pairs, reference_pairs);
      print_json(r);
      rows.push_back(r);
    }
  }
  return rows;
}

// Rates in M pairs/s: wall clock over all threads, per core (wall / threads), and per core from
// processor time (pairs / CPU seconds: robust where other processes share the cores). The ratios
// are ours over the code in that row, from the wall clock and from processor time.
void print_table(const std::vector<Row>& rows) {
  std::printf("\n%-16s %-8s %8s %3s %9s %9s %6s %8s %8s %8s %6s %7s %7s\n", "code", "dist", "n", "thr", "build_s",
              "query_s", "ngb", "Mpair/s", "/core", "/cpu-s", "B/part", "ours/x", "(cpu)");
  for (const Row& r : rows) {
    const Row* ours = nullptr;
    for (const Row& o : rows)
      if (o.code == "ours" && o.dist == r.dist && o.n == r.n && o.threads == r.threads) ours = &o;
    std::printf("%-16s %-8s %8zu %3d %9.3g %9.3g %6.1f %8.1f %8.1f %8.1f %6.1f %7.2f %7.2f\n", r.code.c_str(),
                r.dist.c_str(), r.n, r.threads, r.build_s, r.query_s, double(r.pairs) / double(r.n),
                1e-6 * r.pairs_per_s(), 1e-6 * r.pairs_per_s() / r.threads, 1e-6 * r.pairs_per_cpu_s(),
                r.bytes_per_particle, ours ? ours->pairs_per_s() / r.pairs_per_s() : 0.0,
                ours ? ours->pairs_per_cpu_s() / r.pairs_per_cpu_s() : 0.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  sph::examples::CommandLine cl{"Neighbour search: octree vs nanoflann vs cell-linked list (3-D, double)",
                                "bench_neighbours"};
  std::vector<double> ns{1e4, 1e5, 1e6};
  std::vector<std::string> dists{"uniform", "plummer"};
  std::vector<int> threads{1, 2};
  std::vector<std::string> codes{"ours", "nanoflann", "nanoflann-random", "cell-list", "ours-symmetric"};
  double neighbours = 57;
  std::size_t bucket = sph::Octree<3>::default_bucket_size, group = sph::Octree<3>::default_group_size, leaf = 10;
  std::uint64_t seed = 1;
  cl.add("--n", ns, "particle counts").delimiter(',');
  std::string simd;
  cl.add("--simd", simd,
         "instruction set of the neighbour filter (AVX2, SSE4, EMU128, ...; default: the best this CPU runs)");
  cl.add("--dist", dists, "uniform and/or plummer").delimiter(',').choices({"uniform", "plummer"});
  cl.add("--threads", threads, "OpenMP thread counts").delimiter(',');
  cl.add("--neighbours", neighbours, "mean number of neighbours within 2h");
  cl.add("--codes", codes, "which codes to run")
      .delimiter(',')
      .choices({"ours", "nanoflann", "nanoflann-random", "cell-list", "ours-symmetric"});
  cl.add("--bucket", bucket, "octree leaf bucket size");
  cl.add("--group", group, "octree query group size");
  cl.add("--leaf", leaf, "nanoflann leaf size");
  cl.add("--seed", seed, "random seed");
  if (auto exit_code = cl.parse(argc, argv)) return *exit_code;
  if (!bench::choose_simd(simd, "bench_neighbours")) return 2;
  std::printf("%s\n", bench::build_line().c_str());

  std::vector<Row> all;
  for (const std::string& dist : dists)
    for (const double nd : ns) {
      const auto n = static_cast<std::size_t>(std::llround(nd));
      Setup s = dist == "uniform" ? uniform(n, neighbours, seed) : plummer(n, neighbours, seed);
      calibrate_h(s, neighbours, seed + 2);
      const auto rows = run(s, threads, codes, bucket, group, leaf, seed + 1);
      all.insert(all.end(), rows.begin(), rows.end());
    }
  print_table(all);
  // The targets, from this run.
  std::printf("\nours, ns per pair per core, wall clock and processor time (growth from the smallest N):\n");
  for (const std::string& dist : dists)
    for (const int t : threads) {
      double first = 0, first_cpu = 0;
      for (const Row& r : all)
        if (r.code == "ours" && r.dist == dist && r.threads == t) {
          const double c = r.query_s * t / double(r.pairs), cc = r.cpu_s / double(r.pairs);
          if (first == 0) first = c, first_cpu = cc;
          std::printf("  %-8s threads %d  n %8zu  %6.2f ns x%.2f   cpu %6.2f ns x%.2f\n", dist.c_str(), t, r.n, 1e9 * c,
                      c / first, 1e9 * cc, cc / first_cpu);
        }
    }
  return 0;
}
