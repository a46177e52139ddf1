#include "reference/pair_implicit_oracle.hpp"

#include <Eigen/LU>

namespace sphlub {

PairVelocities ball_melrose_backward_euler(double mi, double mj, double Ii, double Ij, double ai,
                                           double aj, const Vec3& n, double sq, double sh,
                                           double pu, double h_eta, const PairVelocities& in) {
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  using Vec12 = Eigen::Matrix<double, 12, 1>;
  Mat3 S;  // S x = n x x
  S << 0.0, -n.z(), n.y(), n.z(), 0.0, -n.x(), -n.y(), n.x(), 0.0;
  const Mat3 I3 = Mat3::Identity();
  const Mat3 nn = n * n.transpose();
  const Mat3 P = I3 - nn;
  Eigen::Matrix<double, 6, 12> C = Eigen::Matrix<double, 6, 12>::Zero();
  C.block<3, 3>(0, 0) = I3;
  C.block<3, 3>(0, 3) = ai * S;
  C.block<3, 3>(0, 6) = -I3;
  C.block<3, 3>(0, 9) = aj * S;
  C.block<3, 3>(3, 3) = P;
  C.block<3, 3>(3, 9) = -P;
  Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Zero();
  D.block<3, 3>(0, 0) = sq * nn + sh * P;
  D.block<3, 3>(3, 3) = pu * P;
  const Mat12 R = C.transpose() * D * C;
  Vec12 mdiag;
  mdiag << mi, mi, mi, Ii, Ii, Ii, mj, mj, mj, Ij, Ij, Ij;
  const Mat12 M = mdiag.asDiagonal();
  Vec12 U;
  U << in.vi, in.wi, in.vj, in.wj;
  const Vec12 Up = (M + h_eta * R).fullPivLu().solve(M * U);
  return {Up.segment<3>(0), Up.segment<3>(3), Up.segment<3>(6), Up.segment<3>(9)};
}

}  // namespace sphlub
