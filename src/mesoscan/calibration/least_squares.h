// A small dense Levenberg-Marquardt solver with a numerical Jacobian, for the
// calibrations' few-dozen-parameter refinements, and the 6-parameter pose
// update they share.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>

namespace mesoscan {

struct LeastSquaresOptions {
  int max_iterations = 100;
  double relative_tolerance = 1e-10;  // stop when the cost improves less
  double jacobian_step = 1e-6;        // central differences, parameter units
  void Check() const;
};

struct LeastSquaresSummary {
  double initial_rms = 0;
  double final_rms = 0;  // sqrt(|r|^2 / residuals)
  int iterations = 0;
};

// Minimises |r(p)|^2 from *params. `residuals` fills r (same size each
// call). Damping of the identity keeps unobservable directions fixed.
LeastSquaresSummary SolveLeastSquares(
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd*)>&
        residuals,
    Eigen::VectorXd* params, const LeastSquaresOptions& options = {});

// A rigid transform perturbed by 6 parameters (rotation vector in radians,
// applied on the left, then a translation in mm).
Eigen::Isometry3d PerturbPose(const Eigen::Isometry3d& base, const double* p);

// Rotation angle (degrees) and translation distance between two poses.
double RotationDifferenceDeg(const Eigen::Isometry3d& a,
                             const Eigen::Isometry3d& b);
double TranslationDifference(const Eigen::Isometry3d& a,
                             const Eigen::Isometry3d& b);

// The rigid transform nearest (least squares, Kabsch) to taking each
// from[i] to to[i].
Eigen::Isometry3d FitRigidTransform(const std::vector<Eigen::Vector3d>& from,
                                    const std::vector<Eigen::Vector3d>& to);

// The rotation nearest a 3x3 matrix (polar decomposition by SVD).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m);

}  // namespace mesoscan
