#pragma once
// Energy equation. Two forms, both conserving total energy exactly with the momentum equation of
// momentum.hpp (pairs (i,j) and (j,i) cancel in d/dt sum_i m_i (v_i^2/2 + u_i)):
//
//  symmetric (the lecture notes, "the 1/2 comes from symmetrisation"; Monaghan 1992, ARA&A
//  30, 543), with the grad-h factors:
//    D u_i/Dt = 1/2 sum_j m_j [P_i grad_i W_ij(h_i) + P_j grad_i W_ij(h_j)] . v_ij
//  which is exactly 1/2 sum_j m_j (p_j/rho_j^2 + p_i/rho_i^2) v_ij . grad_i W_ij for equal h;
//
//  asymmetric (Springel & Hernquist 2002, MNRAS 333, 649; Price 2012, J. Comput.
//  Phys. 231, 759):
//    D u_i/Dt = P_i sum_j m_j v_ij . grad_i W_ij(h_i)
//  which is the first law du = (p/rho^2) drho along the summation density: it keeps the entropy of
//  every particle constant away from shocks.
// Here P = p/(Omega rho^2), and both return the coefficient of w_ij = v_ij . r_ij/|r_ij|.
namespace sph {

/// 1/2 m_j (P_i dW/dr(h_i) + P_j dW/dr(h_j)) w_ij.
template <class S>
S pressure_heating_symmetric(S mj, S Pi, S Pj, S dWi, S dWj, S w) {
  return S(0.5) * mj * (Pi * dWi + Pj * dWj) * w;
}

/// m_j P_i dW/dr(h_i) w_ij.
template <class S>
S pressure_heating_asymmetric(S mj, S Pi, S dWi, S w) {
  return mj * Pi * dWi * w;
}

}  // namespace sph
