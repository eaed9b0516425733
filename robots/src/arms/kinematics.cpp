#include <vistask/robots/arms/kinematics.hpp>

#include <algorithm>

#include <visp3/core/vpThetaUVector.h>

namespace vistask::robots {

std::optional<vpColVector> solve_ik(const ArmKinematics& arm,
                                    const vpHomogeneousMatrix& wMe_desired,
                                    const vpColVector& q_seed, unsigned max_iterations) {
  const vpColVector lo = arm.q_min(), hi = arm.q_max();
  vpColVector q = q_seed;
  for (unsigned it = 0; it < max_iterations; ++it) {
    const vpHomogeneousMatrix wMe = arm.fMe(q);
    vpColVector err(6);
    const vpTranslationVector dp = wMe_desired.getTranslationVector() - wMe.getTranslationVector();
    const vpThetaUVector dtu(wMe_desired.getRotationMatrix() * wMe.getRotationMatrix().t());
    for (unsigned i = 0; i < 3; ++i) {
      err[i] = dp[i];
      err[3 + i] = dtu[i];
    }
    // Bounded Gauss-Newton step (at most 0.2 rad per joint per iteration); for a redundant
    // arm the null space pulls the joints towards the middle of their ranges, away from
    // the limits.
    const vpMatrix J = arm.fJe(q);
    const vpMatrix J_pinv = J.pseudoInverse(1e-6);
    vpColVector centre(q.size());
    for (unsigned i = 0; i < q.size(); ++i) centre[i] = 0.1 * (0.5 * (lo[i] + hi[i]) - q[i]);
    vpMatrix N;
    N.eye(q.size());
    N -= J_pinv * J;
    vpColVector dq = J_pinv * err + N * centre;
    if (err.frobeniusNorm() < 1e-10 && dq.frobeniusNorm() < 1e-8) return q;
    const double biggest =
        dq.getMaxValue() > -dq.getMinValue() ? dq.getMaxValue() : -dq.getMinValue();
    if (biggest > 0.2) dq *= 0.2 / biggest;
    q += dq;
    for (unsigned i = 0; i < q.size(); ++i) q[i] = std::clamp(q[i], lo[i], hi[i]);
  }
  const vpHomogeneousMatrix wMe = arm.fMe(q);
  const double dp =
      (wMe_desired.getTranslationVector() - wMe.getTranslationVector()).frobeniusNorm();
  const double dr =
      vpThetaUVector(wMe_desired.getRotationMatrix() * wMe.getRotationMatrix().t()).getTheta();
  if (dp < 1e-6 && dr < 1e-6) return q;
  return std::nullopt;
}

}  // namespace vistask::robots
