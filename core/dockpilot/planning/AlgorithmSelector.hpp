#pragma once

#include <Eigen/Dense>
#include <vector>

#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// The fitted parameters of the selector (4.1)-(4.4). There is no real-world driver data set
/// (parameters.md, slip 7): the Gaussians are fitted by `dockpilot calibrate selector` to the
/// start configurations, relative to the slot, for which IAM succeeds in generated scenes, and
/// stored as a versioned file (data/selector_v1.json) that the edge loads.
struct SelectorModel {
  int version = 1;
  /// (4.1): ML mean / covariance of P_s = [x, y, beta, delta] of the start in the slot frame
  /// (origin at the slot pose, x along the slot yaw = out of the slot; angles relative to the
  /// slot yaw, wrapped).
  Eigen::Vector4d start_mean = Eigen::Vector4d::Zero();
  Eigen::Matrix4d start_cov = Eigen::Matrix4d::Identity();
  /// ML mean / covariance of the bounding box BB_w = [x_min, y_min, x_max, y_max] (slot frame)
  /// swept by successful IAM plans.
  Eigen::Vector4d box_mean = Eigen::Vector4d::Zero();
  Eigen::Matrix4d box_cov = Eigen::Matrix4d::Identity();
  double tau_s = 0.5;          ///< (4.3) weight of the likelihood
  double tau_f = 0.5;          ///< (4.3) weight of the workspace feasibility p_f
  double k_obs = 1.0;          ///< (4.4) gain of the obstacle density
  double mu_threshold = 0.5;   ///< IAM needs mu_L >= this
  double rho_threshold = 0.2;  ///< and rho_obs <= this
  int samples = 0;             ///< number of successful starts the Gaussians were fitted on
};

struct SelectorDecision {
  double likelihood = 0.0;  ///< (4.2) divided by its peak value: exp(-d^2 / 2), d Mahalanobis
  double p_f = 0.0;         ///< (4.3) probability that BB_w lies inside the workspace
  double mu_l = 0.0;        ///< (4.3) tau_s likelihood + tau_f p_f
  double rho_obs = 0.0;     ///< (4.4)
  bool choose_iam = false;
};

/// The algorithm selector of the cascade (4.1). (4.2) is used relative to its peak value
/// (2 pi)^-2 |Sigma|^-1/2, so that mu_L and its threshold do not depend on the units of Sigma.
/// p_f is evaluated deterministically: 256 points of a Halton sequence mapped through the
/// Cholesky factor of the box Gaussian (no RNG). rho_obs is the occupied fraction of the mean
/// box (grid cells and static obstacles, sampled on a 0.5 m lattice) times k_obs.
class AlgorithmSelector {
 public:
  explicit AlgorithmSelector(SelectorModel model) : model_(std::move(model)) {}

  SelectorDecision decide(const Scenario& scenario, const TrailerAxleState& start,
                          const ParkingSlot& slot) const;

  /// P_s of (4.1): the start in the slot frame.
  static Eigen::Vector4d relative_start(const TrailerAxleState& start, const ParkingSlot& slot);

  /// Fits mean and covariance by maximum likelihood (4.1); a small ridge keeps the covariance
  /// invertible. Throws std::invalid_argument for fewer than 5 samples.
  static void fit(const std::vector<Eigen::Vector4d>& samples, Eigen::Vector4d& mean,
                  Eigen::Matrix4d& cov);

  double p_f(const Scenario& scenario, const ParkingSlot& slot) const;
  double rho_obs(const Scenario& scenario, const ParkingSlot& slot) const;

  const SelectorModel& model() const { return model_; }

 private:
  SelectorModel model_;
};

}  // namespace dockpilot
