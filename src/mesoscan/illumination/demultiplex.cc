#include "mesoscan/illumination/demultiplex.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

Eigen::MatrixXd DemultiplexClosedForm(const Eigen::MatrixXd& s) {
  const int m = static_cast<int>(s.rows()), n = static_cast<int>(s.cols());
  int on_row = -1;
  for (int j = 0; j < m && on_row < 0; ++j)
    if (s.row(j).isOnes()) on_row = j;
  const bool binary = (s.array() == 0 || s.array() == 1).all();
  const int k = m / 2;
  const bool complements =
      binary && m % 2 == 0 && (s.topRows(k) + s.bottomRows(k)).isOnes();
  if (complements) {
    // Decode from pattern - complement differences, which cancel ambient and
    // black-level light: T_i = 1/2 (2 c_i - 1) on both halves (negated on the
    // complements) plus (1 - k/2) on the all-on row, so again
    // (T S)_ij = 1 - Hamming(c_i, c_j) over the k code bits.
    const Eigen::MatrixXd c = s.topRows(k);
    int on = -1;
    for (int j = 0; j < k && on < 0; ++j)
      if (c.row(j).isOnes()) on = j;
    if (on >= 0) {
      Eigen::MatrixXd t(n, m);
      t.leftCols(k) = c.transpose() - 0.5 * Eigen::MatrixXd::Ones(n, k);
      t.rightCols(k) = -t.leftCols(k);
      t.col(on).array() += 1.0 - k / 2.0;
      return t;
    }
  }
  if (binary && on_row >= 0) {
    Eigen::MatrixXd t = 2.0 * s.transpose() - Eigen::MatrixXd::Ones(n, m);
    t.col(on_row) += (Eigen::VectorXd::Ones(n) - s.colwise().sum().transpose());
    return t;
  }
  if (m == n) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(s);
    Require(lu.isInvertible(), "model", "square multiplex matrix is singular");
    return lu.inverse();
  }
  throw InputError(
      "model: no closed-form demultiplex matrix (needs a 0/1 multiplex matrix "
      "with an all-ones row, or a square invertible one)");
}

void ConstrainedLeastSquaresOptions::Check() const {
  Require(tolerance > 0 && max_sweeps > 0, "least squares options",
          "tolerance and max_sweeps must be positive");
}

Eigen::MatrixXd DemultiplexConstrainedLeastSquares(
    const Eigen::MatrixXd& s, const ConstrainedLeastSquaresOptions& options) {
  options.Check();
  const int m = static_cast<int>(s.rows()), n = static_cast<int>(s.cols());
  // x = U z, U an orthonormal basis of the column space of S (in R^m).
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(s, Eigen::ComputeFullU);
  const int rank = static_cast<int>(svd.rank());
  MESO_CHECK(rank > 0);
  const Eigen::MatrixXd u = svd.matrixU().leftCols(rank);
  const Eigen::MatrixXd a = s.transpose() * u;  // row j: a_j, constraint j
  const Eigen::MatrixXd q = a.transpose() * a;  // objective on feasible set
  const Eigen::LLT<Eigen::MatrixXd> llt(q);
  const Eigen::MatrixXd b = llt.solve(a.transpose());  // column j: Q^-1 a_j
  const Eigen::VectorXd g = (a * b).diagonal();        // a_j^T Q^-1 a_j
  Eigen::MatrixXd t(n, m);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(n);
    double nu = 0;
    Eigen::VectorXd z =
        Eigen::VectorXd::Zero(rank);  // Q^-1 (nu a_i - sum lambda_j a_j)
    bool converged = false;
    for (int sweep = 0; sweep < options.max_sweeps && !converged; ++sweep) {
      double largest_step = 0;
      const double dnu = (1.0 - a.row(i).dot(z)) / g(i);
      nu += dnu;
      z += dnu * b.col(i);
      largest_step = std::max(largest_step, std::abs(dnu) * std::sqrt(g(i)));
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const double next = std::max(0.0, lambda(j) + a.row(j).dot(z) / g(j));
        const double d = next - lambda(j);
        if (d != 0) {
          lambda(j) = next;
          z -= d * b.col(j);
          largest_step = std::max(largest_step, std::abs(d) * std::sqrt(g(j)));
        }
      }
      if (largest_step < options.tolerance) {
        const Eigen::VectorXd y = a * z;
        double violation = std::abs(y(i) - 1.0);
        for (int j = 0; j < n; ++j)
          if (j != i) violation = std::max(violation, y(j));
        converged = violation < 1e3 * options.tolerance;
      }
    }
    MESO_CHECK(converged);
    t.row(i) = (u * z).transpose();
  }
  return t;
}

}  // namespace mesoscan
