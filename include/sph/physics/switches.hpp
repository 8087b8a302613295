#pragma once
// Viscosity switches: keep the artificial viscosity at shocks, remove it elsewhere.
//
// Balsara (1995, J. Comput. Phys. 121, 357) shear limiter, multiplying alpha (and beta) of the pair
// by (f_i + f_j)/2:
//   f_i = |div v_i| / (|div v_i| + |curl v_i| + 1e-4 c_i/h_i)
//
// Morris & Monaghan (1997, J. Comput. Phys. 136, 41), with the source limited by (alpha_max -
// alpha) as in Rosswog, Davies, Thielemann & Piran (2000, A&A 360, 171):
//   D alpha_i/Dt = -(alpha_i - alpha_min)/tau_i + (alpha_max - alpha_i) max(-div v_i, 0),
//   tau_i = h_i / (sigma c_i)
//
// Cullen & Dehnen (2010, MNRAS 408, 669): a local target from the rate of change of
// the divergence, detecting shocks before they arrive,
//   A_i = xi_i max(-D(div v_i)/Dt, 0),   xi_i = (div v_i)^2 / ((div v_i)^2 + |curl v_i|^2),
//   alpha_loc,i = alpha_max H_i^2 A_i / (c_i^2 + H_i^2 A_i),   H_i = support * h_i,
//   alpha_i -> alpha_loc,i if alpha_loc,i > alpha_i, else alpha_i decays to alpha_loc,i as
//   alpha_loc + (alpha_i - alpha_loc) exp(-dt/tau_i);
// with c_i in place of the pair signal velocity and tau_i as above (as the Phantom code does,
// Price et al. 2018, PASA 35, e031), and D(div v)/Dt by the difference of div v over the last step.
#include <algorithm>
#include <cmath>
#include <optional>

#include "sph/core/errors.hpp"

namespace sph {

template <class S = double>
struct SwitchParams {
  S alpha_min = S(0.1);  ///< Morris-Monaghan floor (Cullen-Dehnen decays to alpha_loc >= 0)
  S sigma = S(0.1);      ///< decay rate: tau = h/(sigma c)
  /// alpha_i at the start (evolving switches). Unset: the switch starts at rest, at its floor
  /// (initial_alpha), and rises where it detects compression; the Phantom code's default start
  /// with the Cullen-Dehnen switch is alpha = 0 too (Price et al. 2018, PASA 35, e031).
  /// Initial conditions with a discontinuity at t = 0 set it (the shock tubes start at 1).
  std::optional<S> alpha_initial;

  /// The start value: alpha_initial, else alpha_min (Morris-Monaghan) or 0 (Cullen-Dehnen, whose
  /// alpha decays towards alpha_loc >= 0 and has no floor).
  S initial_alpha(bool cullen_dehnen) const {
    if (alpha_initial) return *alpha_initial;
    return cullen_dehnen ? S(0) : alpha_min;
  }

  void validate(S alpha_max) const {
    if (!(alpha_min >= S(0)) || !(alpha_min <= alpha_max))
      throw InputError(
          message("SwitchParams: alpha_min = ", alpha_min, " (must lie in [0, alpha_max = ", alpha_max, "])"));
    if (!(sigma > S(0)) || !std::isfinite(sigma))
      throw InputError(message("SwitchParams: sigma = ", sigma, " (must be positive)"));
    if (alpha_initial && (!(*alpha_initial >= S(0)) || !std::isfinite(*alpha_initial)))
      throw InputError(message("SwitchParams: alpha_initial = ", *alpha_initial, " (must be >= 0)"));
  }
};

/// Balsara's f_i.
template <class S>
S balsara_factor(S divv, S curlv, S c, S h) {
  const S a = std::abs(divv);
  return a / (a + curlv + S(1e-4) * c / h);
}

/// Morris-Monaghan D alpha_i/Dt.
template <class S>
S morris_monaghan_rate(S alpha, S divv, S c, S h, S alpha_min, S alpha_max, S sigma) {
  const S tau = h / (sigma * c);
  return -(alpha - alpha_min) / tau + (alpha_max - alpha) * std::max(S(0), -divv);
}

/// Cullen-Dehnen alpha_i after a step dt, given div v before (divv_old) and after (divv) it.
template <class S>
S cullen_dehnen_alpha(S alpha, S divv, S divv_old, S curlv, S c, S h, S H, S dt, S alpha_max, S sigma) {
  if (!(dt > S(0))) return alpha;
  const S ddivv = (divv - divv_old) / dt;
  const S d2 = divv * divv, w2 = curlv * curlv;
  const S xi = d2 + w2 > S(0) ? d2 / (d2 + w2) : S(0);
  const S A = xi * std::max(S(0), -ddivv);
  const S aloc = alpha_max * H * H * A / (c * c + H * H * A);
  if (aloc >= alpha) return aloc;
  const S tau = h / (sigma * c);
  return aloc + (alpha - aloc) * std::exp(-dt / tau);
}

}  // namespace sph
