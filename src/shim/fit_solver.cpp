// fit_solver: the Ceres least-squares solve of a lattice fit; see fit_solver.h for the problem.
#include "fit_solver.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <vector>

#include "../core/tffd_frame.h" // header-only: the shim links nothing of the core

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
    double *D = &dW_[27 * f];
    tffd_frame_jacobian(p_->x + 3 * F[0], p_->x + 3 * F[1], p_->x + 3 * F[2], &W_[3 * f], D, D + 9, D + 18);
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
       double scale, int nblocks)
      : frames_(frames), lin_(std::move(lin)), w_(std::move(w)) {
    for (int k = 0; k < 3; k++) {
      n_[k] = scale * n[k];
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
    res[0] = vec3_dot(n_, y);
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

// The residual of term t at the current frames (before weighting): n . (y_t(x) - c_t).
double term_residual(const fit_problem_t *p, const Frames &frames, size_t t) {
  const double *n = p->normal + 3 * t, *c = p->target + 3 * t;
  double y[3] = {-c[0], -c[1], -c[2]};
  for (size_t l = p->lin_offsets[t]; l < p->lin_offsets[t + 1]; l++)
    for (int k = 0; k < 3; k++) y[k] += p->lin_coef[l] * p->x[3 * p->lin_index[l] + k];
  for (size_t e = p->w_offsets[t]; e < p->w_offsets[t + 1]; e++) {
    const double *W = frames.W(p->w_facet[e]);
    for (int k = 0; k < 3; k++) y[k] += p->w_coef[e] * W[k];
  }
  return vec3_dot(n, y);
}

// The IRLS weight rho'(r^2) of a residual: 1 within the loss scale, less beyond.
double irls_weight(int loss, double scale, double r) {
  double s = r * r, d2 = scale * scale;
  if (loss == FIT_LOSS_HUBER) return s <= d2 ? 1.0 : scale / std::sqrt(s);
  if (loss == FIT_LOSS_CAUCHY) return 1.0 / (1.0 + s / d2);
  return 1.0;
}

// Every term is linear in z = (the control vertices it uses, the frames W_f it uses): r_t = g_t . z - d_t, so
// with the weights fixed, sum_t omega_t r_t^2 = |R z - y|^2 + c0 exactly, where R^T R = H = sum omega g g^T
// (Cholesky), R^T y = sum omega d g, c0 = sum omega d^2 - |y|^2. The m + 1 residuals (R z - y, sqrt c0) replace
// the thousands of terms: Ceres' Jacobian has m + 1 rows instead of one per term, and the nonlinearity is
// left where it is, in W(x).
class Compressed : public ceres::CostFunction {
 public:
  Compressed(const Frames *frames, const fit_problem_t *p, std::vector<int> vcol, std::vector<int> fcol,
             std::vector<int> block, Eigen::MatrixXd R, Eigen::VectorXd y, double c0, int nblocks)
      : frames_(frames), p_(p), vcol_(std::move(vcol)), fcol_(std::move(fcol)), block_(std::move(block)),
        R_(std::move(R)), y_(std::move(y)), c0_(std::sqrt(std::max(c0, 0.0))), z_(R_.rows()),
        J_(R_.rows(), 3 * nblocks) {
    set_num_residuals(static_cast<int>(R_.rows()) + 1);
    for (int b = 0; b < nblocks; b++) mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const *const *x, double *res, double **jac) const override {
    const Eigen::Index m = R_.rows();
    for (size_t j = 0; j < vcol_.size(); j++)
      if (vcol_[j] >= 0)
        for (int k = 0; k < 3; k++) z_[vcol_[j] + k] = x[block_[j]][k];
    for (size_t f = 0; f < fcol_.size(); f++)
      if (fcol_[f] >= 0)
        for (int k = 0; k < 3; k++) z_[fcol_[f] + k] = frames_->W(f)[k];
    Eigen::Map<Eigen::VectorXd> r(res, m);
    r.noalias() = R_.triangularView<Eigen::Upper>() * z_;
    r -= y_;
    res[m] = c0_;
    if (!jac) return true;
    J_.setZero();
    for (size_t j = 0; j < vcol_.size(); j++)
      if (vcol_[j] >= 0) J_.block(0, 3 * block_[j], vcol_[j] + 3, 3) += R_.block(0, vcol_[j], vcol_[j] + 3, 3);
    for (size_t f = 0; f < fcol_.size(); f++) {
      if (fcol_[f] < 0) continue;
      const uint32_t *F = p_->facets + 3 * f;
      for (int v = 0; v < 3; v++) {
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> D(frames_->dW(f, v));
        J_.block(0, 3 * block_[F[v]], fcol_[f] + 3, 3).noalias() += R_.block(0, fcol_[f], fcol_[f] + 3, 3) * D;
      }
    }
    size_t nb = parameter_block_sizes().size();
    for (size_t b = 0; b < nb; b++) {
      if (!jac[b]) continue;
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> Jb(jac[b], m + 1, 3);
      Jb.topRows(m) = J_.middleCols<3>(3 * b);
      Jb.row(m).setZero();
    }
    return true;
  }

 private:
  const Frames *frames_;
  const fit_problem_t *p_;
  std::vector<int> vcol_, fcol_, block_; // z column of each control vertex and facet (-1: unused); its block
  Eigen::MatrixXd R_;
  Eigen::VectorXd y_;
  double c0_;
  mutable Eigen::VectorXd z_;
  mutable Eigen::MatrixXd J_;
};

// Folds the weighted terms into Compressed's R, y, c0; false (and the caller keeps one residual per term) when
// H is not positive definite even with a jitter of 1e-6 of its largest diagonal entry.
bool compress(const fit_problem_t *p, const std::vector<double> &omega, const std::vector<int> &vcol,
              const std::vector<int> &fcol, Eigen::Index m, Eigen::MatrixXd *R, Eigen::VectorXd *y, double *c0) {
  // H is made of 3 by 3 blocks sum w c_i c_j n n^T, each symmetric: the upper triangle of blocks, 6 numbers
  // each, packed by block column (half a megabyte for 53 control vertices, where the full H is 1.7 MB)
  const Eigen::Index nb = m / 3;
  std::vector<double> P(static_cast<size_t>(nb * (nb + 1) / 2) * 6, 0.0);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  double dd = 0;
  std::vector<std::pair<int, double>> g;
  for (size_t t = 0; t < p->nterms; t++) {
    double w = omega[t];
    if (!(w > 0)) continue;
    const double *n = p->normal + 3 * t, *c = p->target + 3 * t;
    double d = vec3_dot(n, c);
    const double nn[6] = {w * n[0] * n[0], w * n[0] * n[1], w * n[0] * n[2],
                          w * n[1] * n[1], w * n[1] * n[2], w * n[2] * n[2]};
    g.clear();
    for (size_t l = p->lin_offsets[t]; l < p->lin_offsets[t + 1]; l++)
      g.push_back({vcol[p->lin_index[l]] / 3, p->lin_coef[l]});
    for (size_t e = p->w_offsets[t]; e < p->w_offsets[t + 1]; e++)
      g.push_back({fcol[p->w_facet[e]] / 3, p->w_coef[e]});
    std::sort(g.begin(), g.end());
    for (size_t j = 0; j < g.size(); j++) {
      const int bj = g[j].first;
      const double cj = g[j].second;
      double *col = P.data() + static_cast<size_t>(bj) * (bj + 1) / 2 * 6;
      for (int k = 0; k < 3; k++) b[3 * bj + k] += w * d * cj * n[k];
      for (size_t i = 0; i <= j; i++) {
        // a block column repeated (entries not merged) counts both orders of the pair
        double sij = g[i].second * cj * (i != j && g[i].first == bj ? 2 : 1), *blk = col + 6 * g[i].first;
        for (int k = 0; k < 6; k++) blk[k] += sij * nn[k];
      }
    }
    dd += w * d * d;
  }
  // factor in place (a copy of 1.7 MB costs more than the factorisation, in page faults), with a jitter of
  // the diagonal when H is singular to the last digits (a frame seen by few terms)
  R->resize(m, m);
  auto unpack = [&]() {
    for (Eigen::Index bj = 0; bj < nb; bj++)
      for (Eigen::Index bi = 0; bi <= bj; bi++) {
        const double *blk = P.data() + static_cast<size_t>(bj * (bj + 1) / 2 + bi) * 6;
        const double S[9] = {blk[0], blk[1], blk[2], blk[1], blk[3], blk[4], blk[2], blk[4], blk[5]};
        for (int q = 0; q < 3; q++)
          for (int r = 0; r < 3; r++) (*R)(3 * bi + r, 3 * bj + q) = S[3 * r + q];
      }
  };
  unpack();
  double top = R->diagonal().maxCoeff();
  if (!(top > 0)) return false;
  for (int attempt = 0; attempt < 3; attempt++) {
    if (attempt > 0) unpack();
    R->diagonal().array() += std::pow(1e3, attempt) * 1e-12 * top; // 1e-12, 1e-9, 1e-6
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Upper> llt(*R);
    if (llt.info() != Eigen::Success) continue;
    R->triangularView<Eigen::StrictlyLower>().setZero();
    *y = b;
    R->triangularView<Eigen::Upper>().transpose().solveInPlace(*y);
    *c0 = dd - y->squaredNorm();
    return true;
  }
  return false;
}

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
  frames.PrepareForEvaluation(false, true);
  // the robust loss as IRLS weights, fixed for this solve at the start: rho is concave in r^2, so the
  // weighted sum majorises it and every decrease of the weighted sum decreases the robust energy
  std::vector<double> omega(p->nterms, 0.0);
  std::vector<int> vcol(p->ncontrol, -1), fcol(p->nfacets, -1);
  Eigen::Index m = 0;
  size_t nresiduals = 0;
  for (size_t t = 0; t < p->nterms; t++) {
    if (!(p->weight[t] > 0)) continue;
    omega[t] = p->weight[t] * irls_weight(o->loss, o->loss_scale, term_residual(p, frames, t));
    nresiduals++;
    for (size_t l = p->lin_offsets[t]; l < p->lin_offsets[t + 1]; l++)
      if (vcol[p->lin_index[l]] < 0) vcol[p->lin_index[l]] = static_cast<int>(m), m += 3;
    for (size_t e = p->w_offsets[t]; e < p->w_offsets[t + 1]; e++)
      if (fcol[p->w_facet[e]] < 0) fcol[p->w_facet[e]] = static_cast<int>(m), m += 3;
  }
  if (nresiduals == 0) {
    std::snprintf(err, errlen, "no correspondences to fit");
    return -1;
  }
  ceres::Problem::Options po;
  po.evaluation_callback = &frames;
  ceres::Problem problem(po);
  for (size_t j = 0; j < p->ncontrol; j++) problem.AddParameterBlock(p->x + 3 * j, 3);

  Eigen::MatrixXd R;
  Eigen::VectorXd y;
  double c0 = 0;
  s->compressed = !o->direct && m <= 1500 && static_cast<Eigen::Index>(nresiduals) > m &&
                  compress(p, omega, vcol, fcol, m, &R, &y, &c0);
  if (s->compressed) {
    std::vector<int> block(p->ncontrol, -1);
    std::vector<double *> blocks;
    auto use = [&](uint32_t j) {
      if (block[j] < 0) {
        block[j] = static_cast<int>(blocks.size());
        blocks.push_back(p->x + 3 * j);
      }
    };
    for (size_t j = 0; j < p->ncontrol; j++)
      if (vcol[j] >= 0) use(static_cast<uint32_t>(j));
    for (size_t f = 0; f < p->nfacets; f++)
      if (fcol[f] >= 0)
        for (int v = 0; v < 3; v++) use(p->facets[3 * f + v]);
    int nb = static_cast<int>(blocks.size());
    problem.AddResidualBlock(new Compressed(&frames, p, std::move(vcol), std::move(fcol), std::move(block),
                                            std::move(R), std::move(y), c0, nb),
                             nullptr, blocks);
  } else {
    std::vector<int> local(p->ncontrol, -1);
    std::vector<uint32_t> used;
    std::vector<double *> blocks;
    for (size_t t = 0; t < p->nterms; t++) {
      if (!(omega[t] > 0)) continue;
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
      problem.AddResidualBlock(new Term(&frames, std::move(lin), std::move(wt), p->normal + 3 * t,
                                        p->target + 3 * t, std::sqrt(omega[t]), static_cast<int>(blocks.size())),
                               nullptr, blocks);
    }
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
  o->direct = 0;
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
