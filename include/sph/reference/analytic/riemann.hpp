#pragma once
// Exact solution of the Riemann problem for the 1-D Euler equations of an ideal gas
// (Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed., 2009, chapter 4).
//
// The star pressure p* is the root of the pressure function (Toro eqs. 4.5-4.7)
//   f(p) = f_L(p) + f_R(p) + (u_R - u_L),
//   f_K(p) = (p - p_K) sqrt(A_K / (p + B_K))                 p > p_K   (shock)
//          = 2 c_K / (gamma - 1) ((p / p_K)^z - 1)            p <= p_K  (rarefaction),
//   A_K = 2 / ((gamma + 1) rho_K),  B_K = (gamma - 1) / (gamma + 1) p_K,  z = (gamma - 1) / (2 gamma),
// and u* = (u_L + u_R) / 2 + (f_R(p*) - f_L(p*)) / 2 (eq. 4.9). f is increasing and concave
// (section 4.3.1), so a Newton iteration kept inside the bracket [0, p_hi] (bisection when a step
// leaves it) converges from any start; the start is the two-rarefaction guess (eq. 4.46).
// Star densities: behind a shock (eq. 4.50) rho*_K = rho_K (p* + r p_K) / (r p* + p_K) with
// r = (gamma - 1)/(gamma + 1); behind a rarefaction (eq. 4.53) rho*_K = rho_K (p*/p_K)^(1/gamma).
// Shock speeds from the mass flux Q_K = sqrt((p* + B_K) / A_K) (eqs. 4.52, 4.59):
// S_L = u_L - Q_L / rho_L, S_R = u_R + Q_R / rho_R. Rarefaction heads u_L - c_L, u_R + c_R,
// tails u* -/+ c*_K with c*_K = c_K (p*/p_K)^z, and the fans (eqs. 4.56, 4.63)
//   rho = rho_L [2/(g+1) + (g-1)/((g+1) c_L) (u_L - xi)]^(2/(g-1)),  u = 2/(g+1) (c_L + (g-1)/2 u_L + xi),
//   p = p_L [ same bracket ]^(2g/(g-1)),   and mirrored on the right with c_R -> -c_R.
// Vacuum (section 4.6): a state with rho = p = 0 is vacuum; the other side then expands into it as
// a rarefaction whose front moves at u_L + 2 c_L/(g-1) (right vacuum, eq. 4.77) or
// u_R - 2 c_R/(g-1) (left vacuum, eq. 4.80). Two non-vacuum states generate vacuum between them
// when u_R - u_L >= 2 (c_L + c_R)/(g-1) (the pressure positivity condition, eq. 4.82), i.e. when
// f(0) >= 0; both fans then end at their fronts with vacuum between.
// A cold state (rho > 0, p = 0) is allowed: it can only be shocked (the Noh problem), and the
// formulas above are written in the forms that stay finite for p_K = 0.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sph/core/errors.hpp"

namespace sph::analytic {

/// One gas state in primitive variables.
struct Primitive {
  double rho, v, p;
};

/// The wave that separates a side's initial state from the star region.
enum class Wave { none, shock, rarefaction };

inline const char* to_string(Wave w) {
  switch (w) {
    case Wave::shock: return "shock";
    case Wave::rarefaction: return "rarefaction";
    default: return "none";
  }
}

class ExactRiemann {
 public:
  struct Sample {
    double rho, v, p, eps;
  };

  /// Throws InputError if gamma is not finite and > 1, or a state is not finite, has rho < 0 or
  /// p < 0, or has rho = 0 with p != 0 (vacuum is rho = p = 0).
  ExactRiemann(Primitive left, Primitive right, double gamma) : L_(left), R_(right), g_(gamma) {
    if (!std::isfinite(gamma) || !(gamma > 1))
      throw InputError(message("ExactRiemann: gamma must be finite and > 1, got ", gamma));
    check_state(L_, "left");
    check_state(R_, "right");
    cL_ = sound_speed(L_);
    cR_ = sound_speed(R_);
    solve();
  }

  double gamma() const { return g_; }
  const Primitive& left() const { return L_; }
  const Primitive& right() const { return R_; }

  /// Pressure in the star region; 0 when vacuum() (the pressure of the vacuum between the fans).
  double p_star() const { return p_star_; }
  /// Velocity of the contact. Throws sph::Error when vacuum(): there is no single star velocity
  /// then; the vacuum's edges are vacuum_front_left() and vacuum_front_right().
  double u_star() const {
    if (vacuum_)
      throw Error(message("ExactRiemann::u_star: the solution contains vacuum (fronts at ", front_L_, " and ", front_R_,
                          "), there is no star state"));
    return u_star_;
  }
  /// True if the solution contains vacuum: an input state is vacuum or the states separate so
  /// fast that vacuum forms between them (Toro section 4.6).
  bool vacuum() const { return vacuum_; }
  double vacuum_front_left() const { return front_L_; }
  double vacuum_front_right() const { return front_R_; }
  /// Densities either side of the contact (NaN when vacuum()).
  double rho_star_left() const { return rho_sL_; }
  double rho_star_right() const { return rho_sR_; }
  Wave left_wave() const { return wave_L_; }
  Wave right_wave() const { return wave_R_; }
  /// Newton/bisection iterations used for p* (0 when no root had to be found).
  int iterations() const { return iterations_; }

  /// The self-similar solution at xi = (x - x0) / t.
  Sample sample(double xi) const {
    if (std::isnan(xi)) throw InputError("ExactRiemann::sample: xi is NaN");
    if (vacuum_) return sample_vacuum(xi);
    if (xi <= u_star_) {
      if (wave_L_ == Wave::shock) return xi <= shock_speed_L() ? state(L_) : star(rho_sL_);
      if (xi <= L_.v - cL_) return state(L_);
      if (xi >= u_star_ - star_sound_speed(L_, cL_)) return star(rho_sL_);
      return fan_left(xi);
    }
    if (wave_R_ == Wave::shock) return xi >= shock_speed_R() ? state(R_) : star(rho_sR_);
    if (xi >= R_.v + cR_) return state(R_);
    if (xi <= u_star_ + star_sound_speed(R_, cR_)) return star(rho_sR_);
    return fan_right(xi);
  }

  /// The solution at position x and time t >= 0 for an interface initially at x0. At t = 0 the
  /// initial data (the right state at x = x0).
  Sample at(double x, double t, double x0 = 0) const {
    if (!std::isfinite(x) || !std::isfinite(t) || !std::isfinite(x0) || t < 0)
      throw InputError(
          message("ExactRiemann::at: need finite x, x0 and t >= 0, got x = ", x, ", t = ", t, ", x0 = ", x0));
    if (t == 0) return x < x0 ? state(L_) : state(R_);
    return sample((x - x0) / t);
  }

  /// Speed of the left (right) shock; NaN if that wave is not a shock.
  double shock_speed_L() const {
    return wave_L_ == Wave::shock ? L_.v - mass_flux(L_) / L_.rho : std::numeric_limits<double>::quiet_NaN();
  }
  double shock_speed_R() const {
    return wave_R_ == Wave::shock ? R_.v + mass_flux(R_) / R_.rho : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  static constexpr double nan_ = std::numeric_limits<double>::quiet_NaN();

  void check_state(const Primitive& s, const char* side) const {
    if (!std::isfinite(s.rho) || !std::isfinite(s.v) || !std::isfinite(s.p))
      throw InputError(
          message("ExactRiemann: ", side, " state is not finite (rho = ", s.rho, ", v = ", s.v, ", p = ", s.p, ")"));
    if (s.rho < 0 || s.p < 0)
      throw InputError(message("ExactRiemann: ", side, " state has negative ",
                               s.rho < 0 ? "density rho = " : "pressure p = ", s.rho < 0 ? s.rho : s.p));
    if (s.rho == 0 && s.p != 0)
      throw InputError(
          message("ExactRiemann: ", side, " state has rho = 0 but p = ", s.p, " (a vacuum state needs rho = p = 0)"));
  }

  double sound_speed(const Primitive& s) const { return s.rho > 0 ? std::sqrt(g_ * s.p / s.rho) : 0.0; }
  double z() const { return (g_ - 1) / (2 * g_); }
  double A(const Primitive& s) const { return 2 / ((g_ + 1) * s.rho); }
  double B(const Primitive& s) const { return (g_ - 1) / (g_ + 1) * s.p; }
  double mass_flux(const Primitive& s) const { return std::sqrt((p_star_ + B(s)) / A(s)); }
  double star_sound_speed(const Primitive& s, double c) const { return c * std::pow(p_star_ / s.p, z()); }

  // f_K(p) and f_K'(p), Toro eqs. 4.6, 4.7 and 4.37.
  void pressure_function(double p, const Primitive& s, double c, double& f, double& df) const {
    if (p > s.p) {
      const double a = A(s), b = B(s), q = std::sqrt(a / (p + b));
      f = (p - s.p) * q;
      df = q * (1 - (p - s.p) / (2 * (p + b)));
    } else {
      const double ratio = p / s.p;
      f = 2 * c / (g_ - 1) * (std::pow(ratio, z()) - 1);
      df = std::pow(ratio, -(g_ + 1) / (2 * g_)) / (s.rho * c);
    }
  }
  double f_total(double p, double& df) const {
    double fl, dfl, fr, dfr;
    pressure_function(p, L_, cL_, fl, dfl);
    pressure_function(p, R_, cR_, fr, dfr);
    df = dfl + dfr;
    return fl + fr + (R_.v - L_.v);
  }

  void solve() {
    const bool vacL = L_.rho == 0, vacR = R_.rho == 0;
    if (vacL || vacR) {
      vacuum_ = true;
      wave_L_ = vacL ? Wave::none : Wave::rarefaction;
      wave_R_ = vacR ? Wave::none : Wave::rarefaction;
      // The single front is where the non-vacuum side's fan ends (eqs. 4.77, 4.80); both sides
      // vacuum: vacuum everywhere (fronts put at 0).
      const double front = vacL && vacR ? 0.0 : vacR ? L_.v + 2 * cL_ / (g_ - 1) : R_.v - 2 * cR_ / (g_ - 1);
      front_L_ = front_R_ = front;
      p_star_ = 0;
      u_star_ = rho_sL_ = rho_sR_ = nan_;
      return;
    }
    // Pressure positivity condition (eq. 4.82): f(0) >= 0 means vacuum forms.
    const double du = R_.v - L_.v;
    if (2 * (cL_ + cR_) / (g_ - 1) <= du) {
      vacuum_ = true;
      wave_L_ = wave_R_ = Wave::rarefaction;
      front_L_ = L_.v + 2 * cL_ / (g_ - 1);
      front_R_ = R_.v - 2 * cR_ / (g_ - 1);
      p_star_ = 0;
      u_star_ = rho_sL_ = rho_sR_ = nan_;
      return;
    }
    // Bracket: f(0) < 0 here; grow hi until f(hi) > 0 (f grows like sqrt(p) for large p).
    double lo = 0, hi = std::max(L_.p, R_.p), df;
    if (!(hi > 0)) hi = 1;  // two cold states approaching each other
    for (int k = 0; f_total(hi, df) <= 0; ++k) {
      lo = hi;
      hi *= 4;
      if (k > 2000 || !std::isfinite(hi)) throw Error("ExactRiemann: could not bracket the star pressure");
    }
    // Start: the two-rarefaction guess (eq. 4.46) when both pressures are positive, else the
    // middle of the bracket.
    double p = 0.5 * (lo + hi);
    if (L_.p > 0 && R_.p > 0) {
      const double num = cL_ + cR_ - 0.5 * (g_ - 1) * du;
      const double den = cL_ / std::pow(L_.p, z()) + cR_ / std::pow(R_.p, z());
      const double guess = std::pow(num / den, 1 / z());
      if (guess > lo && guess < hi) p = guess;
    }
    constexpr int max_iter = 200;
    for (iterations_ = 1; iterations_ <= max_iter; ++iterations_) {
      const double f = f_total(p, df);
      if (f == 0) break;
      (f < 0 ? lo : hi) = p;
      double next = p - f / df;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      const double change = std::abs(next - p);
      p = next;
      // Toro's criterion (eq. 4.44) at round-off level, or a bracket collapsed to round-off.
      if (change <= 4 * std::numeric_limits<double>::epsilon() * p ||
          hi - lo <= 4 * std::numeric_limits<double>::epsilon() * hi)
        break;
    }
    if (iterations_ > max_iter)
      throw Error(
          message("ExactRiemann: star pressure did not converge in ", max_iter, " iterations (last p = ", p, ")"));
    p_star_ = p;
    double fl, fr;
    pressure_function(p, L_, cL_, fl, df);
    pressure_function(p, R_, cR_, fr, df);
    u_star_ = 0.5 * (L_.v + R_.v) + 0.5 * (fr - fl);
    const double r = (g_ - 1) / (g_ + 1);
    wave_L_ = p > L_.p ? Wave::shock : Wave::rarefaction;
    wave_R_ = p > R_.p ? Wave::shock : Wave::rarefaction;
    rho_sL_ = wave_L_ == Wave::shock ? L_.rho * (p + r * L_.p) / (r * p + L_.p) : L_.rho * std::pow(p / L_.p, 1 / g_);
    rho_sR_ = wave_R_ == Wave::shock ? R_.rho * (p + r * R_.p) / (r * p + R_.p) : R_.rho * std::pow(p / R_.p, 1 / g_);
  }

  Sample state(const Primitive& s) const { return {s.rho, s.v, s.p, s.rho > 0 ? s.p / ((g_ - 1) * s.rho) : 0.0}; }
  Sample star(double rho) const { return state({rho, u_star_, p_star_}); }

  // Inside the left fan (Toro eq. 4.56) and the right fan (eq. 4.63).
  Sample fan_left(double xi) const {
    const double b = 2 / (g_ + 1) + (g_ - 1) / ((g_ + 1) * cL_) * (L_.v - xi);
    return state({L_.rho * std::pow(b, 2 / (g_ - 1)), 2 / (g_ + 1) * (cL_ + 0.5 * (g_ - 1) * L_.v + xi),
                  L_.p * std::pow(b, 2 * g_ / (g_ - 1))});
  }
  Sample fan_right(double xi) const {
    const double b = 2 / (g_ + 1) - (g_ - 1) / ((g_ + 1) * cR_) * (R_.v - xi);
    return state({R_.rho * std::pow(b, 2 / (g_ - 1)), 2 / (g_ + 1) * (-cR_ + 0.5 * (g_ - 1) * R_.v + xi),
                  R_.p * std::pow(b, 2 * g_ / (g_ - 1))});
  }

  // Vacuum cases (Toro section 4.6): the left state, its fan up to front_L_, vacuum up to
  // front_R_, the right fan, the right state. In vacuum rho = p = eps = 0 and v = 0 (the velocity
  // of vacuum is undefined; 0 is a convention).
  Sample sample_vacuum(double xi) const {
    if (wave_L_ != Wave::none && xi < front_L_) {
      if (xi <= L_.v - cL_) return state(L_);
      return fan_left(xi);
    }
    if (wave_R_ != Wave::none && xi > front_R_) {
      if (xi >= R_.v + cR_) return state(R_);
      return fan_right(xi);
    }
    return {0, 0, 0, 0};
  }

  Primitive L_, R_;
  double g_;
  double cL_ = 0, cR_ = 0;
  double p_star_ = 0, u_star_ = 0, rho_sL_ = 0, rho_sR_ = 0;
  double front_L_ = nan_, front_R_ = nan_;
  bool vacuum_ = false;
  Wave wave_L_ = Wave::none, wave_R_ = Wave::none;
  int iterations_ = 0;
};

}  // namespace sph::analytic
