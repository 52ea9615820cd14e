// icp_solver: the Ceres solve of one point-to-plane ICP step; see icp_solver.h.
#include "icp_solver.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>

namespace {

struct PointToPlane {
  PointToPlane(const double *p, const double *q, const double *n, const double *c, double sw)
      : sw_(sw) {
    for (int k = 0; k < 3; k++) {
      u_[k] = p[k] - c[k];
      d_[k] = c[k] - q[k];  // T(p) - q = s R u + t + (c - q)
      n_[k] = n[k];
    }
  }
  template <typename T>
  bool operator()(const T *w, const T *t, const T *log_s, T *r) const {
    T u[3] = {T(u_[0]), T(u_[1]), T(u_[2])}, Ru[3];
    ceres::AngleAxisRotatePoint(w, u, Ru);
    T s = exp(log_s[0]);
    T e = T(0);
    for (int k = 0; k < 3; k++) e += T(n_[k]) * (s * Ru[k] + t[k] + T(d_[k]));
    r[0] = T(sw_) * e;
    return true;
  }
  double u_[3], d_[3], n_[3], sw_;
};

void set_error(char *err, size_t errlen, const char *what) {
  if (err && errlen) std::snprintf(err, errlen, "%s", what);
}

}  // namespace

extern "C" void icp_solver_defaults(icp_solver_options_t *o) {
  o->scale = 0;
  o->loss = ICP_LOSS_HUBER;
  o->loss_scale = 1.0;
  o->max_iterations = 20;
  o->threads = 1;
}

extern "C" int icp_solve(const icp_problem_t *p, const icp_solver_options_t *o, double delta[16],
                         icp_solver_summary_t *s, char *err, size_t errlen) {
  try {
    if (p->n == 0) {
      set_error(err, errlen, "no correspondences to solve for");
      return -1;
    }
    if (!(o->loss_scale > 0) && o->loss != ICP_LOSS_NONE) {
      set_error(err, errlen, "the loss scale must be positive");
      return -1;
    }
    double w[3] = {0, 0, 0}, t[3] = {0, 0, 0}, log_s = 0;
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.enable_fast_removal = false;
    ceres::Problem problem(po);
    std::unique_ptr<ceres::LossFunction> loss;
    if (o->loss == ICP_LOSS_HUBER) loss.reset(new ceres::HuberLoss(o->loss_scale));
    else if (o->loss == ICP_LOSS_CAUCHY) loss.reset(new ceres::CauchyLoss(o->loss_scale));
    for (size_t i = 0; i < p->n; i++) {
      double wi = p->weights ? p->weights[i] : 1.0;
      if (!(wi > 0)) continue;
      auto *cost = new ceres::AutoDiffCostFunction<PointToPlane, 1, 3, 3, 1>(
          new PointToPlane(p->points + 3 * i, p->targets + 3 * i, p->normals + 3 * i, p->centre, std::sqrt(wi)));
      problem.AddResidualBlock(cost, loss.get(), w, t, &log_s);
    }
    if (problem.NumResidualBlocks() == 0) {
      set_error(err, errlen, "every correspondence has zero weight");
      return -1;
    }
    if (!o->scale) problem.SetParameterBlockConstant(&log_s);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    so.max_num_iterations = o->max_iterations > 0 ? o->max_iterations : 20;
    so.num_threads = o->threads > 0 ? o->threads : 1;
    so.logging_type = ceres::SILENT;
    so.function_tolerance = 1e-10;
    so.parameter_tolerance = 1e-10;
    so.gradient_tolerance = 1e-14;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem, &sum);
    if (s) {
      s->iterations = (int)sum.iterations.size();
      s->initial_cost = sum.initial_cost;
      s->final_cost = sum.final_cost;
      s->usable = sum.IsSolutionUsable();
      std::snprintf(s->message, sizeof s->message, "%s", sum.message.c_str());
    }
    if (!sum.IsSolutionUsable()) {
      if (err && errlen) std::snprintf(err, errlen, "the icp step did not converge: %s", sum.message.c_str());
      return -1;
    }
    double R[9];
    ceres::AngleAxisToRotationMatrix(w, ceres::RowMajorAdapter3x3(R));
    double sc = std::exp(log_s);
    const double *c = p->centre;
    for (int r = 0; r < 3; r++) {
      double off = c[r] + t[r];
      for (int q = 0; q < 3; q++) {
        delta[4 * r + q] = sc * R[3 * r + q];
        off -= sc * R[3 * r + q] * c[q];
      }
      delta[4 * r + 3] = off;
    }
    delta[12] = delta[13] = delta[14] = 0;
    delta[15] = 1;
    return 0;
  } catch (const std::bad_alloc &) {
    set_error(err, errlen, "not enough memory for the ICP solve");
  } catch (const std::exception &e) {
    if (err && errlen) std::snprintf(err, errlen, "icp solve failed: %s", e.what());
  } catch (...) {
    set_error(err, errlen, "icp solve failed: unknown exception");
  }
  return -1;
}
