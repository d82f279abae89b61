#pragma once
// The regressors of a serial arm, computed from its kinematics (never written
// by hand), as a RegressorFamily (model/regressor.h):
//
//   standard   Y(q, q', v, a) π: the Newton–Euler regressor over the standard
//              parameters (model/serial_arm.h), friction at v = σ' (as (3.4.11))
//   base       the identifiable (base) parameters: Y at random states stacked
//              and factored by QR with column pivoting (Gautier's method); the
//              r columns kept, with the others regrouped into them:
//              Y_dep = Y_base β, π_b = π_kept + β π_dep. Rank tolerance: a pivot
//              counts when |R_kk| > 1e-9 |R_00|.
//   jointwise  the thesis's joint-wise regressor (4.6.5)-(4.6.6) per joint: row i
//              keeps the base columns that act on joint i, with joint i's own
//              copy of their parameters; friction on q' (as (4.6.5))
//   decoupled  (5.3.11) per joint: W = [diag(a), diag(v)], parameters the
//              diagonal M_d (its true value: M_ii averaged over configurations)
//              and the viscous coefficients
//
// On a flexible-joint arm the reflected actuator inertia and damping Je, Be
// (6.3.5) add to the armature and viscous parameters of each joint.

#include <memory>
#include <string>
#include <vector>

#include "racsim/model/regressor.h"
#include "racsim/model/serial_arm.h"

namespace racsim::model {

/// The base parameters of an arm, found numerically.
struct BaseParameters {
  std::vector<int> kept;       ///< standard columns kept (in pivot order)
  std::vector<int> regrouped;  ///< standard columns expressed through the kept ones
  Eigen::MatrixXd beta;        ///< kept.size() x regrouped.size(): Y_regrouped = Y_kept beta
  double tolerance = 1e-9;     ///< relative rank tolerance on |R_kk|
  int samples = 0;             ///< random states stacked
  int rank() const { return static_cast<int>(kept.size()); }
  /// π_b = π_kept + β π_regrouped.
  ParamVec map(const ParamVec& pi) const;
};

/// Gautier's method on `arm` (its regressor's columns; its parameters do not matter).
BaseParameters find_base_parameters(const SerialArm& arm);

class SerialRegressors final : public RegressorFamily {
 public:
  /// The regressors of `d` with the drive columns `terms`; `compensate`: the parts of the
  /// dynamics they evaluate (all by default; the base set is found on all of them).
  SerialRegressors(std::shared_ptr<const SerialDescription> d, DriveTerms terms, ModelTerms compensate = {});
  std::vector<std::string> names() const override { return {"standard", "base", "jointwise", "decoupled"}; }
  std::unique_ptr<Regressor> make(const std::string& name) const override;
  std::string default_for(const std::string& scheme) const override;
  bool partial_models() const override { return true; }

  struct Shared;  // the kinematic model, the base set, the joint-wise split

 private:
  std::shared_ptr<const Shared> shared_;
};

}  // namespace racsim::model
