#pragma once
// The imitation loss between a rollout and a demonstration (both T x D, rows are samples),
// templated on the scalar for ceres::Jet.

#include <Eigen/Core>
#include <cmath>

#include "base/name_table.h"

namespace ltldmp::learn::train {

enum class ImitationLoss {
  kSquared,       // paper eq. 4: mean over samples of the squared distance
  kMeanDistance,  // the authors' code: mean over samples of the distance
};

/// Their names in files and on the command line.
inline constexpr base::Named<ImitationLoss> kImitationLossNames[] = {
    {"squared", ImitationLoss::kSquared}, {"mean_distance", ImitationLoss::kMeanDistance}};

template <typename T>
T Imitation(const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& rollout,
            const Eigen::MatrixXd& demonstration, ImitationLoss kind) {
  using std::sqrt;
  T total(0.0);
  for (Eigen::Index t = 0; t < rollout.rows(); ++t) {
    T squared(0.0);
    for (Eigen::Index d = 0; d < rollout.cols(); ++d) {
      const T diff = rollout(t, d) - demonstration(t, d);
      squared += diff * diff;
    }
    // sqrt has no derivative at 0: a sample that matches exactly contributes 0 and no gradient.
    total += kind == ImitationLoss::kSquared ? squared
                                             : (squared > T(0.0) ? sqrt(squared) : T(0.0));
  }
  return total / double(rollout.rows());
}

// The same with its gradient with respect to the rollout, written to `d_rollout`.
inline double ImitationWithGradient(const Eigen::MatrixXd& rollout,
                                    const Eigen::MatrixXd& demonstration, ImitationLoss kind,
                                    Eigen::MatrixXd* d_rollout) {
  const Eigen::MatrixXd diff = rollout - demonstration;
  const double samples = static_cast<double>(rollout.rows());
  if (kind == ImitationLoss::kSquared) {
    *d_rollout = (2.0 / samples) * diff;
    return diff.squaredNorm() / samples;
  }
  const Eigen::VectorXd distance = diff.rowwise().norm();
  d_rollout->resize(diff.rows(), diff.cols());
  for (Eigen::Index t = 0; t < diff.rows(); ++t) {
    d_rollout->row(t) = distance(t) > 0 ? Eigen::RowVectorXd(diff.row(t) / (distance(t) * samples))
                                        : Eigen::RowVectorXd::Zero(diff.cols());
  }
  return distance.sum() / samples;
}

}  // namespace ltldmp::learn::train
