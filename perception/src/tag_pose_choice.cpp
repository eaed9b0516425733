#include <vistask/perception/tag_pose_choice.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace vistask::perception {

namespace {
double finite_or_inf(double r) {
  return std::isfinite(r) ? r : std::numeric_limits<double>::infinity();
}
}  // namespace

double rotation_angle(const vpHomogeneousMatrix& aMb, const vpHomogeneousMatrix& aMc) {
  // trace(aRb^T aRc) from the elements: no temporary matrices (vpArray2D allocates).
  double trace = 0.0;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) trace += aMb[i][j] * aMc[i][j];
  // The trace gives the angle over all of [0, pi]; theta-u loses accuracy near pi.
  const double c = 0.5 * (trace - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

void choose_tag_pose_in_place(const PoseCandidate& first, const PoseCandidate* second,
                              const vpHomogeneousMatrix* previous, double flip_ratio,
                              bool& take_second, bool& ambiguous) {
  take_second = false;
  ambiguous = false;
  if (!second || rotation_angle(first.cMt, second->cMt) < same_solution_angle) return;
  const double r1 = finite_or_inf(first.residual), r2 = finite_or_inf(second->residual);
  const double lo = std::min(r1, r2), hi = std::max(r1, r2);
  // lo == hi covers two exact fits (both residuals 0) as well as two equal ones.
  ambiguous = std::isfinite(hi) && (hi == lo || hi <= flip_ratio * lo);
  take_second = r2 < r1;
  if (ambiguous && previous) {
    take_second = rotation_angle(*previous, second->cMt) < rotation_angle(*previous, first.cMt);
  }
}

PoseChoice choose_tag_pose(const PoseCandidate& first, const std::optional<PoseCandidate>& second,
                           const std::optional<vpHomogeneousMatrix>& previous, double flip_ratio) {
  bool take_second = false, ambiguous = false;
  choose_tag_pose_in_place(first, second ? &*second : nullptr, previous ? &*previous : nullptr,
                           flip_ratio, take_second, ambiguous);
  if (!second || rotation_angle(first.cMt, second->cMt) < same_solution_angle)
    return PoseChoice{first.cMt, first.residual, false, std::nullopt};
  const PoseCandidate& chosen = take_second ? *second : first;
  const PoseCandidate& other = take_second ? first : *second;
  return PoseChoice{chosen.cMt, chosen.residual, ambiguous, other};
}

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// The tag's corners in its frame and their normalised image coordinates.
struct Corners {
  std::array<Vec3, 4> X;
  std::array<Eigen::Vector2d, 4> x;
};

double cost(const Corners& c, const Mat3& R, const Vec3& t, bool& in_front) {
  double sum = 0.0;
  in_front = true;
  for (int i = 0; i < 4; ++i) {
    const Vec3 P = R * c.X[i] + t;
    if (!(P.z() > 0.0)) in_front = false;
    const double ex = P.x() / P.z() - c.x[i].x(), ey = P.y() / P.z() - c.x[i].y();
    sum += ex * ex + ey * ey;
  }
  return sum;
}

Mat3 rodrigues(const Vec3& w) {
  const double theta = w.norm();
  Mat3 K;
  K << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  if (theta < 1e-12) return Mat3::Identity() + K;
  const double a = std::sin(theta) / theta, b = (1.0 - std::cos(theta)) / (theta * theta);
  return Mat3::Identity() + a * K + b * K * K;
}

// Levenberg-Marquardt on the 8 reprojection errors over a left-multiplied twist
// (P' = P + nu + omega x P); returns the final cost, or a negative value on failure.
// `converged`: it stopped on a vanishing step or decrease, or on a cost that no damping
// lowers any more, not on the iteration limit (a saddle it crawls along, not a minimum).
double refine(const Corners& c, Mat3& R, Vec3& t, bool& converged) {
  converged = false;
  bool in_front = false;
  double f = cost(c, R, t, in_front);
  if (!in_front || !std::isfinite(f)) return -1.0;
  double mu = 1e-6;
  for (int it = 0; it < 100 && !converged; ++it) {
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Jte = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i = 0; i < 4; ++i) {
      const Vec3 P = R * c.X[i] + t;
      const double iz = 1.0 / P.z(), u = P.x() * iz, v = P.y() * iz;
      const double e[2] = {u - c.x[i].x(), v - c.x[i].y()};
      // d(u, v)/dP, then dP/d(nu, omega) = [I, -[P]x].
      Eigen::Matrix<double, 2, 6> J;
      J << iz, 0, -u * iz, -u * P.y() * iz, P.z() * iz + u * P.x() * iz, -P.y() * iz, 0, iz,
          -v * iz, -(P.z() * iz + v * P.y() * iz), v * P.x() * iz, P.x() * iz;
      JtJ.noalias() += J.transpose() * J;
      Jte.noalias() += J.transpose() * Eigen::Vector2d(e[0], e[1]);
    }
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      Eigen::Matrix<double, 6, 6> A = JtJ;
      for (int k = 0; k < 6; ++k) A(k, k) *= 1.0 + mu;
      const Eigen::Matrix<double, 6, 1> d = -A.ldlt().solve(Jte);
      if (!d.allFinite()) return -1.0;
      const Mat3 dR = rodrigues(d.tail<3>());
      const Mat3 R_new = dR * R;
      const Vec3 t_new = dR * t + d.head<3>();
      bool front = false;
      const double f_new = cost(c, R_new, t_new, front);
      if (front && f_new <= f) {
        const bool done = d.squaredNorm() < 1e-24 || f - f_new <= 1e-15 * f;
        R = R_new;
        t = t_new;
        f = f_new;
        mu = std::max(mu * 0.1, 1e-12);
        accepted = true;
        converged = done;
      } else {
        mu *= 10.0;
      }
    }
    // No damping lowers the cost: a minimum to the precision of doubles.
    if (!accepted) converged = true;
  }
  // Keep the rotation orthonormal to the precision of doubles.
  Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = svd.matrixU() * svd.matrixV().transpose();
  return cost(c, R, t, in_front);
}

void write(const Mat3& R, const Vec3& t, double residual, PoseCandidate& out) {
  if (out.cMt.getRows() != 4 || out.cMt.getCols() != 4) out.cMt = vpHomogeneousMatrix();
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) out.cMt[i][j] = R(i, j);
    out.cMt[i][3] = t(i);
    out.cMt[3][i] = 0.0;
  }
  out.cMt[3][3] = 1.0;
  out.residual = residual;
}

}  // namespace

int planar_tag_poses(const std::array<vpImagePoint, 4>& corners_px, const vpCameraParameters& cam,
                     double tag_size, PoseCandidate& first, PoseCandidate& second) {
  if (!(tag_size > 0.0) || !std::isfinite(tag_size) || !(cam.get_px() > 0.0) ||
      !(cam.get_py() > 0.0))
    return 0;
  const double h = tag_size / 2;
  const double unit[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  Corners c;
  for (int i = 0; i < 4; ++i) {
    c.X[i] = Vec3(h * unit[i][0], h * unit[i][1], 0.0);
    c.x[i] = Eigen::Vector2d((corners_px[i].get_u() - cam.get_u0()) / cam.get_px(),
                             (corners_px[i].get_v() - cam.get_v0()) / cam.get_py());
    if (!c.x[i].allFinite()) return 0;
  }
  // Homography of the unit square's corners (+-1) to the normalised points, h22 = 1.
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const double X = unit[i][0], Y = unit[i][1], x = c.x[i].x(), y = c.x[i].y();
    A.row(2 * i) << X, Y, 1, 0, 0, 0, -x * X, -x * Y;
    A.row(2 * i + 1) << 0, 0, 0, X, Y, 1, -y * X, -y * Y;
    b(2 * i) = x;
    b(2 * i + 1) = y;
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(A);
  if (!lu.isInvertible()) return 0;
  const Eigen::Matrix<double, 8, 1> g = lu.solve(b);
  // Columns for tag-frame coordinates (X / h): H = H_unit diag(1/h, 1/h, 1).
  // IPPE (Collins & Bartoli 2014, "Infinitesimal plane-based pose estimation"): the two
  // rotations from the homography's Jacobian at the tag's centre, which differ by the
  // mirrored tilt; then each translation by linear least squares, each pose refined.
  const double H[3][3] = {
      {g(0) / h, g(1) / h, g(2)}, {g(3) / h, g(4) / h, g(5)}, {g(6) / h, g(7) / h, 1.0}};
  const double vx = H[0][2], vy = H[1][2];
  const double J00 = H[0][0] - vx * H[2][0], J01 = H[0][1] - vx * H[2][1];
  const double J10 = H[1][0] - vy * H[2][0], J11 = H[1][1] - vy * H[2][1];
  // Rv turns the optical axis onto the line of sight to the centre.
  Mat3 Rv = Mat3::Identity();
  const double nv = std::hypot(vx, vy);
  if (nv > 1e-15) {
    const Vec3 k(-vy / nv, vx / nv, 0.0);
    const double theta = std::atan(nv);  // angle between (0, 0, 1) and (vx, vy, 1)
    Rv = rodrigues(theta * k);
  }
  const double b00 = Rv(0, 0) - vx * Rv(2, 0), b01 = Rv(0, 1) - vx * Rv(2, 1);
  const double b10 = Rv(1, 0) - vy * Rv(2, 0), b11 = Rv(1, 1) - vy * Rv(2, 1);
  const double det = b00 * b11 - b01 * b10;
  if (!(std::abs(det) > 1e-15)) return 0;
  const double i00 = b11 / det, i01 = -b01 / det, i10 = -b10 / det, i11 = b00 / det;
  const double a00 = i00 * J00 + i01 * J10, a01 = i00 * J01 + i01 * J11;
  const double a10 = i10 * J00 + i11 * J10, a11 = i10 * J01 + i11 * J11;
  const double p = a00 * a00 + a01 * a01, q = a00 * a10 + a01 * a11, r = a10 * a10 + a11 * a11;
  const double gamma = std::sqrt(0.5 * (p + r + std::sqrt((p - r) * (p - r) + 4.0 * q * q)));
  if (!(gamma > 0.0) || !std::isfinite(gamma)) return 0;
  const double r00 = a00 / gamma, r01 = a01 / gamma, r10 = a10 / gamma, r11 = a11 / gamma;
  const double c0 = std::sqrt(std::max(0.0, 1.0 - r00 * r00 - r10 * r10));
  double c1 = std::sqrt(std::max(0.0, 1.0 - r01 * r01 - r11 * r11));
  if (-r00 * r01 - r10 * r11 < 0) c1 = -c1;
  auto rotation = [&](double sign) {
    Mat3 M;
    const Vec3 x(r00, r10, sign * c0), y(r01, r11, sign * c1);
    M.col(0) = x;
    M.col(1) = y;
    M.col(2) = x.cross(y);
    Mat3 R = Rv * M;
    Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return Mat3(svd.matrixU() * svd.matrixV().transpose());
  };
  // t by least squares on x_i ((R X_i)_z + t_z) = (R X_i)_x + t_x (and y).
  auto translation = [&](const Mat3& R) {
    Mat3 N = Mat3::Zero();
    Vec3 rhs = Vec3::Zero();
    for (int i = 0; i < 4; ++i) {
      const Vec3 RX = R * c.X[i];
      const double x = c.x[i].x(), y = c.x[i].y();
      const Vec3 ax(1.0, 0.0, -x), ay(0.0, 1.0, -y);
      N += ax * ax.transpose() + ay * ay.transpose();
      rhs += ax * (x * RX.z() - RX.x()) + ay * (y * RX.z() - RX.y());
    }
    return Vec3(N.ldlt().solve(rhs));
  };
  Mat3 R = rotation(1.0), R2 = rotation(-1.0);
  Vec3 t = translation(R), t2 = translation(R2);
  bool converged = false;
  double r1 = refine(c, R, t, converged);
  bool converged2 = false;
  double r2 = refine(c, R2, t2, converged2);
  if (!(r1 >= 0.0) || (r2 >= 0.0 && converged2 && r2 < r1)) {
    std::swap(R, R2);
    std::swap(t, t2);
    std::swap(r1, r2);
    std::swap(converged, converged2);
  }
  if (!(r1 >= 0.0)) return 0;
  write(R, t, r1, first);
  if (!(r2 >= 0.0) || !converged2) return 1;
  const double trace = (R.transpose() * R2).trace();
  if (std::acos(std::clamp(0.5 * (trace - 1.0), -1.0, 1.0)) < 1e-3) return 1;
  write(R2, t2, r2, second);
  return 2;
}

}  // namespace vistask::perception
