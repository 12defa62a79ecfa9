#include "mesoscan/calibration/least_squares.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>
#include <vector>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

void LeastSquaresOptions::Check() const {
  Require(max_iterations >= 1 && relative_tolerance > 0 && jacobian_step > 0,
          "least squares", "iterations, tolerance and step must be positive");
}

LeastSquaresSummary SolveLeastSquares(
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd*)>&
        residuals,
    Eigen::VectorXd* params, const LeastSquaresOptions& options) {
  options.Check();
  Eigen::VectorXd& p = *params;
  Eigen::VectorXd r;
  residuals(p, &r);
  MESO_CHECK(r.size() > 0);
  const double n = static_cast<double>(r.size());
  double cost = r.squaredNorm();
  LeastSquaresSummary summary;
  summary.initial_rms = std::sqrt(cost / n);
  double lambda = 1e-3;
  Eigen::MatrixXd j(r.size(), p.size());
  Eigen::VectorXd plus, minus, trial_r;
  for (int it = 0; it < options.max_iterations; ++it) {
    summary.iterations = it + 1;
    for (int k = 0; k < p.size(); ++k) {
      Eigen::VectorXd q = p;
      q[k] += options.jacobian_step;
      residuals(q, &plus);
      q[k] -= 2 * options.jacobian_step;
      residuals(q, &minus);
      j.col(k) = (plus - minus) / (2 * options.jacobian_step);
    }
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd jtr = j.transpose() * r;
    const double scale = std::max(1e-12, jtj.diagonal().maxCoeff());
    bool improved = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += Eigen::VectorXd::Constant(p.size(), lambda * scale);
      const Eigen::VectorXd step = a.ldlt().solve(-jtr);
      const Eigen::VectorXd trial = p + step;
      residuals(trial, &trial_r);
      const double trial_cost = trial_r.squaredNorm();
      if (std::isfinite(trial_cost) && trial_cost < cost) {
        const double gain = (cost - trial_cost) / std::max(cost, 1e-300);
        p = trial;
        r = trial_r;
        cost = trial_cost;
        lambda = std::max(lambda / 3, 1e-12);
        improved = true;
        if (gain < options.relative_tolerance) it = options.max_iterations;
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
  }
  summary.final_rms = std::sqrt(cost / n);
  return summary;
}

Eigen::Isometry3d PerturbPose(const Eigen::Isometry3d& base, const double* p) {
  const Eigen::Vector3d w(p[0], p[1], p[2]);
  const double angle = w.norm();
  Eigen::Isometry3d pose = base;
  if (angle > 0)
    pose.linear() =
        Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * base.linear();
  pose.translation() += Eigen::Vector3d(p[3], p[4], p[5]);
  return pose;
}

double RotationDifferenceDeg(const Eigen::Isometry3d& a,
                             const Eigen::Isometry3d& b) {
  const Eigen::AngleAxisd d(a.linear() * b.linear().transpose());
  return std::abs(d.angle()) * 180 / M_PI;
}

double TranslationDifference(const Eigen::Isometry3d& a,
                             const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) =
      (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Eigen::Isometry3d FitRigidTransform(const std::vector<Eigen::Vector3d>& from,
                                    const std::vector<Eigen::Vector3d>& to) {
  MESO_CHECK(from.size() == to.size() && from.size() >= 3);
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    cf += from[i] / from.size();
    ct += to[i] / to.size();
  }
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i)
    h += (to[i] - ct) * (from[i] - cf).transpose();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = NearestRotation(h);
  t.translation() = ct - t.linear() * cf;
  return t;
}

}  // namespace mesoscan
