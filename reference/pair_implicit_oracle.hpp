// The oracle for the implicit pair update of the `ball_melrose` lubrication with spin: backward
// Euler (M + h eta R) U' = M U of one sphere pair, with U = (v_i, w_i, v_j, w_j), M = diag(m_i,
// I_i, m_j, I_j) and R = C^T D C assembled as an explicit 12 x 12 matrix from its definition
// (C maps U to the relative surface velocity u = v_i - v_j + a_i n x w_i + a_j n x w_j and the
// tangential relative spin P (w_i - w_j); D = diag(a_sq nn + a_sh P, a_pu P)), solved by
// full-pivot LU. Deliberately direct; the closed-form sweep in effects/lubrication.cpp is tested
// against it.
#pragma once
#include "core/types.hpp"

namespace sphlub {

struct PairVelocities {
  Vec3 vi, wi, vj, wj;
};

// h_eta = sub-step times viscosity factor; sq, sh, pu the pair's coefficients (a, a, a^3);
// n the unit vector from j to i.
PairVelocities ball_melrose_backward_euler(double mi, double mj, double Ii, double Ij, double ai,
                                           double aj, const Vec3& n, double sq, double sh,
                                           double pu, double h_eta, const PairVelocities& in);

}  // namespace sphlub
