// Demultiplex matrices T for non-square coded multiplex matrices S (thesis
// 4.3): T S has ones on the diagonal and <= 0 elsewhere (eq. 4.12).
#pragma once

#include <Eigen/Core>

namespace mesoscan {

// Closed form for any 0/1 S with an all-ones row (the always-on MSB):
//   T_i = 2 c_i - 1 + (1 - |c_i|) e_on,
// with c_i the i-th column of S, |c_i| its number of ones and e_on the unit
// vector of the all-ones row. Then (T S)_ij = 1 - Hamming(c_i, c_j), which is
// 1 on the diagonal and <= 0 off it for distinct codes. This replaces the
// thesis's garbled eq. 4.25 and reproduces eq. 4.29. It is the constrained
// least-squares solution below whenever the code set is complete (N =
// 2^(bits-1)); for other N that optimum differs (see demultiplex_test.cc).
// With complements (second half of the rows = 1 - first half) T works on
// pattern - complement differences and (T S)_ij = 1 - Hamming over the code
// bits, the least-squares optimum's T S. Other square invertible S (Hadamard,
// SINGLE) get S^-1. Throws InputError when neither applies.
Eigen::MatrixXd DemultiplexClosedForm(const Eigen::MatrixXd& s);

struct ConstrainedLeastSquaresOptions {
  double tolerance = 1e-10;  // on primal feasibility and on dual steps
  int max_sweeps = 200000;   // coordinate-ascent sweeps over the constraints
  void Check() const;
};

// The thesis's construction (eq. 4.13): for every row i of T, minimise
// 1/2 ||S^T x - e_i||^2 subject to (S^T x)_j <= 0 for j != i and
// (S^T x)_i = 1. Solved by coordinate ascent on the dual (Hildreth), in the
// row space of S so that rank-deficient S (complements) work too.
Eigen::MatrixXd DemultiplexConstrainedLeastSquares(
    const Eigen::MatrixXd& s,
    const ConstrainedLeastSquaresOptions& options = {});

}  // namespace mesoscan
