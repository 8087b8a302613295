#pragma once
// Momentum equation, symmetrised (lecture notes; Monaghan 1992, ARA&A 30, 543), with
// the grad-h correction for adaptive smoothing lengths (Springel & Hernquist 2002, MNRAS 333,
// 649; Price 2012, J. Comput. Phys. 231, 759):
//   D v_i/Dt = - sum_j m_j [ p_i/(Omega_i rho_i^2) grad_i W_ij(h_i) + p_j/(Omega_j rho_j^2) grad_i W_ij(h_j) ]
// For fixed, equal h (Omega = 1) this is exactly the notes' form
//   D v_i/Dt = - sum_j m_j (p_j/rho_j^2 + p_i/rho_i^2) grad_i W_ij.
// Both kernel gradients point along r_ij, so each pair force is central and antisymmetric:
// linear and angular momentum are conserved by construction.
namespace sph {

/// The radial coefficient of particle j's pressure force on i: a_i += coeff * r_ij/|r_ij|, with
///   coeff = -m_j (P_i dW/dr(r, h_i) + P_j dW/dr(r, h_j)),   P = p/(Omega rho^2).
template <class S>
S pressure_force(S mj, S Pi, S Pj, S dWi, S dWj) {
  return -mj * (Pi * dWi + Pj * dWj);
}

/// P_i = p_i/(Omega_i rho_i^2).
template <class S>
S pressure_over_rho2(S p, S rho, S omega) {
  return p / (omega * rho * rho);
}

}  // namespace sph
