#include <vistask/vs/interaction.hpp>

#include <cmath>
#include <exception>
#include <utility>

#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/visual_features/vpFeaturePoint.h>

namespace vistask::vs {

namespace {

tasks::EvalResult failed(tasks::EvalResult r, std::size_t camera, const tasks::Primitive& p) {
  r.camera = camera;
  if (r.term.empty()) r.term = p.name();
  return r;
}

// Calls a user callable of the model; an exception becomes CallableThrew naming it.
template <class F>
bool call_model(const char* what, tasks::EvalResult& thrown, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    thrown = tasks::EvalResult::threw(what, e.what());
  } catch (...) {
    thrown = tasks::EvalResult::threw(what, "an exception that is not a std::exception");
  }
  return false;
}

}  // namespace

tasks::EvalResult task_jacobian(const tasks::Task& task, const tasks::Views& views, double time,
                                const vpColVector& q, const ModelJacobian& model, std::size_t dof,
                                vpMatrix& L, RowsToFill fill) {
  const std::size_t cameras = views.camera_count();
  const unsigned rows = static_cast<unsigned>(task.rows(cameras));
  const unsigned cols = static_cast<unsigned>(dof);
  if (fill == RowsToFill::All || L.getRows() != rows || L.getCols() != cols)
    L.resize(rows, cols, true);
  std::vector<double> gradient;
  vpMatrix J, frame_J;
  unsigned row = 0;
  for (std::size_t l = 0; l < task.level_count(); ++l)
    for (const tasks::Term& term : task.level(l)) {
      const tasks::Primitive& prim = *term.primitive;
      const std::size_t k = prim.rows();
      auto write = [&](unsigned r0, std::size_t i, unsigned j, double v) {
        if (term.dofs.selects(j)) L[r0 + static_cast<unsigned>(i)][j] += term.weight * v;
      };
      switch (prim.space()) {
        case tasks::Space::Image: {
          if (fill == RowsToFill::Known) {
            row += static_cast<unsigned>(k * cameras);
            break;
          }
          if (!model.features)
            return failed(tasks::EvalResult::with(tasks::EvalStatus::NotAvailable, "image motion"),
                          0, prim);
          gradient.resize(2 * k);
          const std::vector<std::string> names = prim.features();
          for (std::size_t c = 0; c < cameras; ++c, row += static_cast<unsigned>(k)) {
            const tasks::EvalContext ctx{views, c, time, q};
            for (const std::string& f : names) {
              const vpImagePoint* p = views[c].find(f);
              if (p == nullptr) return failed(tasks::EvalResult::missing(f), c, prim);
              tasks::EvalResult thrown;
              if (!call_model("the model's feature motion (ModelJacobian::features)", thrown,
                              [&] { return model.features(c, f, *p, J); })) {
                if (!thrown.ok()) return failed(thrown, c, prim);
                continue;
              }
              if (J.getRows() != 2 || J.getCols() != dof)
                return failed(tasks::EvalResult::degenerate(f), c, prim);
              tasks::EvalResult r = prim.error_gradient(ctx, f, gradient.data());
              if (!r.ok()) return failed(r, c, prim);
              for (std::size_t i = 0; i < k; ++i)
                for (unsigned j = 0; j < dof; ++j)
                  write(row, i, j, gradient[2 * i] * J[0][j] + gradient[2 * i + 1] * J[1][j]);
            }
          }
          break;
        }
        case tasks::Space::Cartesian: {
          const tasks::EvalContext ctx{views, 0, time, q};
          if (!model.frames) {
            if (fill == RowsToFill::All)
              return failed(tasks::EvalResult::with(tasks::EvalStatus::NotAvailable,
                                                    "frame twist of " + prim.twist_frame()),
                            0, prim);
            row += static_cast<unsigned>(k);
            break;
          }
          if (fill == RowsToFill::Known)
            for (std::size_t i = 0; i < k; ++i)
              for (unsigned j = 0; j < dof; ++j) L[row + static_cast<unsigned>(i)][j] = 0.0;
          gradient.resize(6 * k);
          tasks::EvalResult r = prim.twist_jacobian(ctx, gradient.data());
          if (!r.ok()) return failed(r, 0, prim);
          tasks::EvalResult thrown;
          const bool read = call_model("the model's frame twist (ModelJacobian::frames)", thrown,
                                       [&] { return model.frames(prim.twist_frame(), frame_J); });
          if (!thrown.ok()) return failed(thrown, 0, prim);
          if (!read || frame_J.getRows() != 6 || frame_J.getCols() != dof)
            return failed(
                tasks::EvalResult::with(tasks::EvalStatus::PoseMissing, prim.twist_frame()), 0,
                prim);
          for (std::size_t i = 0; i < k; ++i)
            for (unsigned j = 0; j < dof; ++j) {
              double v = 0.0;
              for (unsigned a = 0; a < 6; ++a) v += gradient[6 * i + a] * frame_J[a][j];
              write(row, i, j, v);
            }
          row += static_cast<unsigned>(k);
          break;
        }
        case tasks::Space::Joint: {
          const tasks::EvalContext ctx{views, 0, time, q};
          if (q.size() != dof)
            return failed(tasks::EvalResult::with(tasks::EvalStatus::JointsMissing, "q"), 0, prim);
          if (fill == RowsToFill::Known)
            for (std::size_t i = 0; i < k; ++i)
              for (unsigned j = 0; j < dof; ++j) L[row + static_cast<unsigned>(i)][j] = 0.0;
          gradient.resize(k * dof);
          tasks::EvalResult r = prim.joint_jacobian(ctx, gradient.data());
          if (!r.ok()) return failed(r, 0, prim);
          for (std::size_t i = 0; i < k; ++i)
            for (unsigned j = 0; j < dof; ++j) write(row, i, j, gradient[i * dof + j]);
          row += static_cast<unsigned>(k);
          break;
        }
      }
    }
  return {};
}

tasks::EvalResult task_jacobian(const tasks::Task& task, const tasks::Views& views,
                                const FeatureMotion& motion, std::size_t dof, vpMatrix& L) {
  static const vpColVector no_joints;
  return task_jacobian(task, views, 0.0, no_joints, ModelJacobian{motion, {}}, dof, L);
}

FrameJacobian commanded_frame_jacobian(std::string frame) {
  return [frame = std::move(frame)](const std::string& f, vpMatrix& J) {
    if (f != frame) return false;
    J.eye(6);
    return true;
  };
}

FeatureMotion eye_in_hand_points(std::vector<vpCameraParameters> cameras, FeatureDepth depth) {
  return
      [cameras = std::move(cameras), depth = std::move(depth)](
          std::size_t camera, const std::string& feature, const vpImagePoint& p_px, vpMatrix& J) {
        if (camera >= cameras.size()) return false;
        const std::optional<double> Z = depth(camera, feature);
        if (!Z || !(*Z > 0.0) || !std::isfinite(*Z)) return false;
        const vpCameraParameters& cam = cameras[camera];
        double x = 0.0, y = 0.0;
        vpPixelMeterConversion::convertPoint(cam, p_px, x, y);
        vpFeaturePoint s;
        s.buildFrom(x, y, *Z);
        J = s.interaction();
        for (unsigned j = 0; j < J.getCols(); ++j) {
          J[0][j] *= cam.get_px();
          J[1][j] *= cam.get_py();
        }
        return true;
      };
}

FeatureMotion eye_to_hand_points(std::vector<vpCameraParameters> cameras,
                                 std::vector<vpHomogeneousMatrix> wMc,
                                 std::function<vpHomogeneousMatrix()> wMe, FeatureDepth depth) {
  FeatureMotion in_camera = eye_in_hand_points(cameras, std::move(depth));
  return
      [in_camera = std::move(in_camera), wMc = std::move(wMc), wMe = std::move(wMe)](
          std::size_t camera, const std::string& feature, const vpImagePoint& p_px, vpMatrix& J) {
        if (camera >= wMc.size()) return false;
        vpMatrix J_c;
        if (!in_camera(camera, feature, p_px, J_c)) return false;
        // The point moves with e: relative to the camera, the camera moves the other way.
        J = -1.0 * (J_c * vpVelocityTwistMatrix(wMc[camera].inverse() * wMe()));
        return true;
      };
}

FeatureMotion through_robot(FeatureMotion camera_motion, TwistJacobian cJq) {
  return
      [camera_motion = std::move(camera_motion), cJq = std::move(cJq)](
          std::size_t camera, const std::string& feature, const vpImagePoint& p_px, vpMatrix& J) {
        vpMatrix J_c, cJ;
        if (!camera_motion(camera, feature, p_px, J_c)) return false;
        if (!cJq(cJ) || cJ.getRows() != J_c.getCols()) return false;
        J = J_c * cJ;
        return true;
      };
}

ModelJacobian eye_to_hand_model(std::vector<vpCameraParameters> cameras,
                                std::vector<vpHomogeneousMatrix> wMc,
                                std::map<std::string, vpTranslationVector> points_e,
                                std::function<vpHomogeneousMatrix()> wMe, ArmJacobian eJe) {
  auto depth = [wMc, points_e, wMe](std::size_t c, const std::string& f) -> std::optional<double> {
    const auto it = points_e.find(f);
    if (it == points_e.end() || c >= wMc.size()) return std::nullopt;
    return (wMc[c].inverse() * wMe() * it->second)[2];
  };
  ModelJacobian model;
  model.features = through_robot(eye_to_hand_points(std::move(cameras), std::move(wMc), wMe, depth),
                                 [eJe](vpMatrix& J) { return eJe(J); });
  model.frames = [eJe](const std::string& frame, vpMatrix& J) { return frame == "e" && eJe(J); };
  return model;
}

ModelJacobian eye_in_hand_model(std::vector<vpCameraParameters> cameras, FeatureDepth depth,
                                const vpHomogeneousMatrix& eMc, ArmJacobian eJe) {
  const vpVelocityTwistMatrix cVe(eMc.inverse());
  auto cJq = [cVe, eJe](vpMatrix& J) {
    vpMatrix e;
    if (!eJe(e)) return false;
    J = cVe * e;
    return true;
  };
  ModelJacobian model;
  model.features = through_robot(eye_in_hand_points(std::move(cameras), std::move(depth)), cJq);
  model.frames = [cJq, eJe](const std::string& frame, vpMatrix& J) {
    if (frame == "c") return cJq(J);
    if (frame == "e") return eJe(J);
    return false;
  };
  return model;
}

}  // namespace vistask::vs
