#pragma once
//! \file task_test_helpers.hpp
//! Small helpers shared by the tasks tests: pixels by (u, v), vectors from lists, the
//! evaluation context of one camera, and error-message checks.

#include <initializer_list>
#include <string>

#include <gtest/gtest.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpImagePoint.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/context.hpp>

namespace vistask::tasks::test {

//! The pixel (u, v) (vpImagePoint takes (i = v, j = u)).
inline vpImagePoint uv(double u, double v) {
  return vpImagePoint(v, u);
}

//! A vector from a list.
inline vpColVector vec(std::initializer_list<double> x) {
  vpColVector out(static_cast<unsigned>(x.size()));
  unsigned i = 0;
  for (double v : x) out[i++] = v;
  return out;
}

//! No joint readout.
inline const vpColVector kNoJoints;

//! One camera seeing one feature.
inline Views one_camera(const std::string& feature, const vpImagePoint& p) {
  Views v(1);
  v[0].set(feature, p);
  return v;
}

//! The context of `camera` of `views` at time 0, without joints (or with q).
inline EvalContext ctx(const Views& views, std::size_t camera = 0) {
  return {views, camera, 0.0, kNoJoints};
}
inline EvalContext ctx_q(const Views& views, const vpColVector& q) {
  return {views, 0, 0.0, q};
}

//! Expects f to throw vistask::Error whose message contains `part`.
template <class F>
void expect_error(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "expected vistask::Error containing '" << part << "'";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace vistask::tasks::test
