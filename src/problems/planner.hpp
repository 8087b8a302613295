#pragma once
// Accuracy planner: given a target L1 error on a shock tube, which method and resolution reach
// it cheapest, from measured (N, wall time, L1) points (bench/accuracy_vs_speed writes them:
// DIR/accuracy_vs_speed.csv, read by read_accuracy_table; a compiled-in copy of one run is
// sod_accuracy_table() in analytic/sod_accuracy_table.hpp).
//
// Model, per method, between measured resolutions N_k < N_{k+1}: log L1 and log wall are
// interpolated linearly in log N (a local power law, L1 ~ N^-q_k, wall ~ N^r_k). Beyond the
// finest measurement the last interval's power law is continued, at most `max_extrapolation`
// times the finest N (farther is refused: the data say nothing there). A target the coarsest
// measurement already meets gives the coarsest measured N: a scene models no more than its
// accuracy needs, and no less than was measured. Errors at discontinuities converge at first
// order (the fitted orders are in the bench's DIR/accuracy_vs_speed_orders.csv), so halving a
// target costs about twice the resolution and, with the CFL step, about four times the time.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "sph/core/errors.hpp"

namespace sph::analytic {

/// One measured point: a method at resolution n (cells or particles in the tube).
struct Measurement {
  std::string method;
  std::size_t n = 0;
  double wall_s = 0, l1_rho = 0, l1_v = 0, l1_p = 0;
};

enum class ErrorNorm { rho, v, p };

inline double error_of(const Measurement& m, ErrorNorm q) {
  return q == ErrorNorm::rho ? m.l1_rho : q == ErrorNorm::v ? m.l1_v : m.l1_p;
}
inline const char* to_string(ErrorNorm q) {
  return q == ErrorNorm::rho ? "L1_rho" : q == ErrorNorm::v ? "L1_v" : "L1_p";
}

/// What the planner proposes.
struct Plan {
  std::string method;
  std::size_t n = 0;
  double predicted_l1 = 0, predicted_wall_s = 0;
  bool extrapolated = false;  ///< n lies beyond the finest measurement of this method
};

/// Read accuracy_vs_speed.csv (columns method, n, wall_s, L1_rho, L1_v, L1_p, in any order,
/// others ignored). Throws InputError naming the file, line and column of anything malformed.
inline std::vector<Measurement> read_accuracy_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(message("read_accuracy_table: cannot open '", path, "'"));
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  std::string line;
  if (!std::getline(in, line)) throw InputError(message("read_accuracy_table: '", path, "' is empty"));
  const auto head = split(line);
  const char* want[6] = {"method", "n", "wall_s", "L1_rho", "L1_v", "L1_p"};
  std::size_t col[6];
  for (int k = 0; k < 6; ++k) {
    const auto it = std::find(head.begin(), head.end(), want[k]);
    if (it == head.end())
      throw InputError(message("read_accuracy_table: '", path, "' has no column '", want[k], "' in its header"));
    col[k] = std::size_t(it - head.begin());
  }
  std::vector<Measurement> t;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    if (line.empty()) continue;
    const auto f = split(line);
    auto num = [&](int k) {
      if (col[k] >= f.size())
        throw InputError(message("read_accuracy_table: ", path, ":", lineno, ": column '", want[k], "' missing"));
      try {
        std::size_t used = 0;
        const double v = std::stod(f[col[k]], &used);
        if (used != f[col[k]].size() || !std::isfinite(v) || !(v > 0)) throw std::invalid_argument("");
        return v;
      } catch (const std::exception&) {
        throw InputError(message("read_accuracy_table: ", path, ":", lineno, ": column '", want[k], "' = '", f[col[k]],
                                 "' is not a positive finite number"));
      }
    };
    if (col[0] >= f.size() || f[col[0]].empty())
      throw InputError(message("read_accuracy_table: ", path, ":", lineno, ": no method name"));
    Measurement m;
    m.method = f[col[0]];
    m.n = static_cast<std::size_t>(std::llround(num(1)));
    m.wall_s = num(2), m.l1_rho = num(3), m.l1_v = num(4), m.l1_p = num(5);
    t.push_back(m);
  }
  if (t.empty()) throw InputError(message("read_accuracy_table: '", path, "' has a header but no rows"));
  return t;
}

namespace detail {
// The measurements of one method, sorted by n; throws if there are fewer than two.
inline std::vector<Measurement> series(std::string_view method, const std::vector<Measurement>& table) {
  std::vector<Measurement> s;
  for (const auto& m : table)
    if (m.method == method) s.push_back(m);
  std::sort(s.begin(), s.end(), [](const Measurement& a, const Measurement& b) { return a.n < b.n; });
  if (s.size() < 2)
    throw InputError(message("planner: method '", method, "' has ", s.size(),
                             " measured resolutions; need at least 2 to interpolate"));
  for (std::size_t k = 1; k < s.size(); ++k)
    if (s[k].n == s[k - 1].n)
      throw InputError(message("planner: method '", method, "' is measured twice at n = ", s[k].n));
  return s;
}
// log-log interpolation of f between (n0, f0) and (n1, f1), continued beyond.
inline double loglog(double n, double n0, double f0, double n1, double f1) {
  const double slope = std::log(f1 / f0) / std::log(n1 / n0);
  return f0 * std::exp(slope * std::log(n / n0));
}
}  // namespace detail

/// Predicted L1 error (norm q) and wall time of `method` at resolution n.
inline Plan predict(std::string_view method, double n, const std::vector<Measurement>& table,
                    ErrorNorm q = ErrorNorm::rho) {
  const auto s = detail::series(method, table);
  std::size_t k = 0;
  while (k + 2 < s.size() && n > double(s[k + 1].n)) ++k;
  const auto &a = s[k], &b = s[k + 1];
  Plan p;
  p.method = std::string(method);
  p.n = static_cast<std::size_t>(std::llround(n));
  p.predicted_l1 = detail::loglog(n, double(a.n), error_of(a, q), double(b.n), error_of(b, q));
  p.predicted_wall_s = detail::loglog(n, double(a.n), a.wall_s, double(b.n), b.wall_s);
  p.extrapolated = n > double(s.back().n);
  return p;
}

/// The smallest resolution (a multiple of `multiple`, e.g. 9 for the 8:1 SPH Sod split) at which
/// `method` reaches L1 <= target_l1 in norm q, by the model of the header comment. Throws
/// InputError if the target is not positive or would need more than max_extrapolation times the
/// finest measured resolution, or the method converges not at all in the data.
inline Plan plan_for(std::string_view method, double target_l1, const std::vector<Measurement>& table,
                     ErrorNorm q = ErrorNorm::rho, std::size_t multiple = 1, double max_extrapolation = 4) {
  if (!(target_l1 > 0) || !std::isfinite(target_l1))
    throw InputError(message("planner: target L1 = ", target_l1, " (must be positive and finite)"));
  if (multiple < 1) throw InputError("planner: multiple must be >= 1");
  const auto s = detail::series(method, table);
  auto round_up = [multiple](double n) {
    const auto m = double(multiple);
    return std::max(m, std::ceil(n / m * (1 - 1e-9)) * m);  // 800.0000001 is 800
  };
  if (error_of(s.front(), q) <= target_l1) return predict(method, round_up(double(s.front().n)), table, q);
  // first interval whose finer end meets the target; else continue the last one
  std::size_t k = 0;
  while (k + 2 < s.size() && error_of(s[k + 1], q) > target_l1) ++k;
  const auto &a = s[k], &b = s[k + 1];
  const double ea = error_of(a, q), eb = error_of(b, q);
  if (!(eb < ea))
    throw InputError(message("planner: ", method, " does not converge in ", to_string(q), " between n = ", a.n, " (",
                             ea, ") and n = ", b.n, " (", eb, "): no resolution reaches ", target_l1));
  const double order = -std::log(eb / ea) / std::log(double(b.n) / double(a.n));
  const double n = double(a.n) * std::pow(ea / target_l1, 1 / order);
  if (n > max_extrapolation * double(s.back().n))
    throw InputError(message("planner: ", method, " would need n = ", std::llround(n), " for ", to_string(q),
                             " <= ", target_l1, ", beyond ", max_extrapolation,
                             " times the finest measurement (n = ", s.back().n, ", ", error_of(s.back(), q), ")"));
  return predict(method, round_up(n), table, q);
}

/// Just the resolution: what the shock-tube examples call for --target-l1.
inline std::size_t plan_resolution(std::string_view method, double target_l1, const std::vector<Measurement>& table,
                                   ErrorNorm q = ErrorNorm::rho, std::size_t multiple = 1) {
  return plan_for(method, target_l1, table, q, multiple).n;
}

/// The cheapest (smallest predicted wall time) of all methods in the table that reach the
/// target within their extrapolation limit; throws InputError if none does.
inline Plan plan_cheapest(double target_l1, const std::vector<Measurement>& table, ErrorNorm q = ErrorNorm::rho) {
  std::vector<std::string> methods;
  for (const auto& m : table)
    if (std::find(methods.begin(), methods.end(), m.method) == methods.end()) methods.push_back(m.method);
  Plan best;
  best.predicted_wall_s = std::numeric_limits<double>::infinity();
  std::string why;
  for (const auto& m : methods) {
    try {
      const Plan p = plan_for(m, target_l1, table, q);
      if (p.predicted_wall_s < best.predicted_wall_s) best = p;
    } catch (const InputError& e) {
      why += std::string("\n  ") + e.what();
    }
  }
  if (best.method.empty())
    throw InputError(message("planner: no method reaches ", to_string(q), " <= ", target_l1, ":", why));
  return best;
}

}  // namespace sph::analytic
