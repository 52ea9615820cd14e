// fit_solver: the Ceres least-squares solve of a lattice fit; see fit_solver.h for the problem.
#include "fit_solver.h"

#include <ceres/ceres.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <new>
#include <vector>

namespace {

// W = N / sqrt|N| of every facet and its derivatives, shared by every term at one evaluation point.
class Frames : public ceres::EvaluationCallback {
 public:
  explicit Frames(const fit_problem_t *p) : p_(p), W_(3 * p->nfacets), dW_(27 * p->nfacets) {}
  void PrepareForEvaluation(bool, bool new_point) override {
    if (!new_point && ready_) return;
    for (size_t f = 0; f < p_->nfacets; f++) compute(f);
    ready_ = true;
  }
  const double *W(size_t f) const { return &W_[3 * f]; }
  // derivative of W_f with respect to its corner v (0, 1, 2): row-major 3 by 3
  const double *dW(size_t f, int v) const { return &dW_[27 * f + 9 * v]; }
  void compute(size_t f) {
    const uint32_t *F = p_->facets + 3 * f;
    const double *a = p_->x + 3 * F[0], *b = p_->x + 3 * F[1], *c = p_->x + 3 * F[2];
    double U[3], V[3], CB[3];
    for (int k = 0; k < 3; k++) {
      U[k] = b[k] - a[k];
      V[k] = c[k] - a[k];
      CB[k] = c[k] - b[k];
    }
    double N[3] = {U[1] * V[2] - U[2] * V[1], U[2] * V[0] - U[0] * V[2], U[0] * V[1] - U[1] * V[0]};
    double len = std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    double *W = &W_[3 * f], *D = &dW_[27 * f];
    if (!(len > 0)) {
      std::memset(W, 0, 3 * sizeof(double));
      std::memset(D, 0, 27 * sizeof(double));
      return;
    }
    double s = 1.0 / std::sqrt(len), n[3] = {N[0] / len, N[1] / len, N[2] / len}, J[9];
    for (int k = 0; k < 3; k++) W[k] = N[k] * s;
    for (int r = 0; r < 3; r++)
      for (int q = 0; q < 3; q++) J[3 * r + q] = ((r == q) - 0.5 * n[r] * n[q]) * s;
    // dN/da = [c - b]x, dN/db = -[V]x, dN/dc = [U]x; [x]x column s is x cross e_s
    const double *vecs[3] = {CB, V, U};
    const double sign[3] = {1, -1, 1};
    for (int v = 0; v < 3; v++) {
      const double *x = vecs[v];
      const double X[9] = {0, -x[2], x[1], x[2], 0, -x[0], -x[1], x[0], 0};
      for (int r = 0; r < 3; r++)
        for (int q = 0; q < 3; q++)
          D[9 * v + 3 * r + q] =
              sign[v] * (J[3 * r] * X[q] + J[3 * r + 1] * X[3 + q] + J[3 * r + 2] * X[6 + q]);
    }
  }

 private:
  const fit_problem_t *p_;
  std::vector<double> W_, dW_;
  bool ready_ = false;
};

// One point-to-plane term: r = n . (y(x) - c), y the t-FFD map of fit_solver.h.
class Term : public ceres::CostFunction {
 public:
  struct Lin {
    int block;
    double c;
  };
  struct Wt {
    uint32_t facet;
    int block[3];
    double c;
  };
  Term(const Frames *frames, std::vector<Lin> lin, std::vector<Wt> w, const double n[3], const double t[3],
       int nblocks)
      : frames_(frames), lin_(std::move(lin)), w_(std::move(w)) {
    for (int k = 0; k < 3; k++) {
      n_[k] = n[k];
      t_[k] = t[k];
    }
    set_num_residuals(1);
    for (int b = 0; b < nblocks; b++) mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const *const *x, double *res, double **jac) const override {
    double y[3] = {-t_[0], -t_[1], -t_[2]};
    for (const Lin &l : lin_)
      for (int k = 0; k < 3; k++) y[k] += l.c * x[l.block][k];
    for (const Wt &e : w_) {
      const double *W = frames_->W(e.facet);
      for (int k = 0; k < 3; k++) y[k] += e.c * W[k];
    }
    res[0] = n_[0] * y[0] + n_[1] * y[1] + n_[2] * y[2];
    if (!jac) return true;
    size_t nb = parameter_block_sizes().size();
    for (size_t b = 0; b < nb; b++)
      if (jac[b]) std::memset(jac[b], 0, 3 * sizeof(double));
    for (const Lin &l : lin_)
      if (jac[l.block])
        for (int k = 0; k < 3; k++) jac[l.block][k] += l.c * n_[k];
    for (const Wt &e : w_)
      for (int v = 0; v < 3; v++) {
        double *J = jac[e.block[v]];
        if (!J) continue;
        const double *D = frames_->dW(e.facet, v);
        for (int s = 0; s < 3; s++)
          J[s] += e.c * (n_[0] * D[s] + n_[1] * D[3 + s] + n_[2] * D[6 + s]);
      }
    return true;
  }

 private:
  const Frames *frames_;
  std::vector<Lin> lin_;
  std::vector<Wt> w_;
  double n_[3], t_[3];
};

class Displacement : public ceres::SizedCostFunction<3, 3> {
 public:
  Displacement(const double *rest, double scale) : scale_(scale) {
    for (int k = 0; k < 3; k++) rest_[k] = rest[k];
  }
  bool Evaluate(double const *const *x, double *res, double **jac) const override {
    for (int k = 0; k < 3; k++) res[k] = scale_ * (x[0][k] - rest_[k]);
    if (jac && jac[0]) {
      std::memset(jac[0], 0, 9 * sizeof(double));
      for (int k = 0; k < 3; k++) jac[0][4 * k] = scale_;
    }
    return true;
  }

 private:
  double rest_[3], scale_;
};

int solve(const fit_problem_t *p, const fit_solver_options_t *o, fit_solver_summary_t *s, char *err,
          size_t errlen) {
  Frames frames(p);
  ceres::Problem::Options po;
  po.evaluation_callback = &frames;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (size_t j = 0; j < p->ncontrol; j++) problem.AddParameterBlock(p->x + 3 * j, 3);

  std::unique_ptr<ceres::LossFunction> robust;
  if (o->loss == FIT_LOSS_HUBER) robust.reset(new ceres::HuberLoss(o->loss_scale));
  else if (o->loss == FIT_LOSS_CAUCHY) robust.reset(new ceres::CauchyLoss(o->loss_scale));
  std::map<double, std::unique_ptr<ceres::LossFunction>> losses;

  std::vector<int> local(p->ncontrol, -1);
  std::vector<uint32_t> used;
  std::vector<double *> blocks;
  size_t nresiduals = 0;
  for (size_t t = 0; t < p->nterms; t++) {
    double w = p->weight[t];
    if (!(w > 0)) continue;
    used.clear();
    blocks.clear();
    auto block_of = [&](uint32_t j) {
      if (local[j] < 0) {
        local[j] = static_cast<int>(used.size());
        used.push_back(j);
        blocks.push_back(p->x + 3 * j);
      }
      return local[j];
    };
    std::vector<Term::Lin> lin;
    std::vector<Term::Wt> wt;
    for (size_t l = p->lin_offsets[t]; l < p->lin_offsets[t + 1]; l++)
      lin.push_back({block_of(p->lin_index[l]), p->lin_coef[l]});
    for (size_t e = p->w_offsets[t]; e < p->w_offsets[t + 1]; e++) {
      uint32_t f = p->w_facet[e];
      const uint32_t *F = p->facets + 3 * f;
      wt.push_back({f, {block_of(F[0]), block_of(F[1]), block_of(F[2])}, p->w_coef[e]});
    }
    for (uint32_t j : used) local[j] = -1;
    auto &loss = losses[w];
    if (!loss) loss.reset(new ceres::ScaledLoss(robust.get(), w, ceres::DO_NOT_TAKE_OWNERSHIP));
    problem.AddResidualBlock(new Term(&frames, std::move(lin), std::move(wt), p->normal + 3 * t,
                                      p->target + 3 * t, static_cast<int>(blocks.size())),
                             loss.get(), blocks);
    nresiduals++;
  }
  if (nresiduals == 0) {
    std::snprintf(err, errlen, "no correspondences to fit");
    return -1;
  }
  if (o->regularize > 0)
    for (size_t j = 0; j < p->ncontrol; j++)
      problem.AddResidualBlock(new Displacement(p->rest + 3 * j, std::sqrt(o->regularize)), nullptr,
                               p->x + 3 * j);

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  if (3 * p->ncontrol <= 1500)
    so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
           ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE))
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  else
    so.linear_solver_type = ceres::CGNR;
  so.max_num_iterations = o->max_iterations;
  so.function_tolerance = o->function_tolerance;
  so.gradient_tolerance = o->gradient_tolerance;
  so.parameter_tolerance = o->parameter_tolerance;
  so.num_threads = o->threads > 0 ? o->threads : 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  std::string why;
  if (!so.IsValid(&why)) {
    std::snprintf(err, errlen, "invalid solver options: %s", why.c_str());
    return -1;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  s->iterations = static_cast<int>(summary.iterations.size() > 0 ? summary.iterations.size() - 1 : 0);
  s->initial_cost = summary.initial_cost;
  s->final_cost = summary.final_cost;
  s->usable = summary.IsSolutionUsable();
  std::snprintf(s->message, sizeof s->message, "%s", summary.message.c_str());
  if (!s->usable) {
    std::snprintf(err, errlen, "the least-squares solve failed: %s", summary.message.c_str());
    return -1;
  }
  return 0;
}

}  // namespace

extern "C" void fit_solver_defaults(fit_solver_options_t *o) {
  o->loss = FIT_LOSS_HUBER;
  o->loss_scale = 1.0;
  o->regularize = 0;
  o->max_iterations = 10;
  o->function_tolerance = 1e-6;
  o->gradient_tolerance = 1e-10;
  o->parameter_tolerance = 1e-8;
  o->threads = 2;
}

extern "C" int fit_solve(const fit_problem_t *p, const fit_solver_options_t *o, fit_solver_summary_t *s,
                         char *err, size_t errlen) {
  std::memset(s, 0, sizeof *s);
  try {
    return solve(p, o, s, err, errlen);
  } catch (const std::bad_alloc &) {
    std::snprintf(err, errlen, "not enough memory");
  } catch (const std::exception &e) {
    std::snprintf(err, errlen, "the least-squares solve failed: %s", e.what());
  } catch (...) {
    std::snprintf(err, errlen, "the least-squares solve failed: unknown exception");
  }
  return -1;
}
