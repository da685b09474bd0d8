// GSL's gsl_multifit_nlinear (trust region, Levenberg-Marquardt subproblem, More scaling, QR)
// driven over a FitProblem. No exception crosses the C callbacks: a trial point whose curve
// fails gets a penalty residual (GSL rejects the step and shrinks the trust region: GSL has no
// "cannot evaluate here" code, an error status would end the iteration); a failed Jacobian or
// start curve returns GSL_EBADFUNC with its message kept.
#include "analysis/fit_lm.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace afm::analysis::detail {
namespace {

/// A predicted Gauss-Newton step below this many standard errors in every parameter ends the iteration.
constexpr double kStepInSigma = 1e-2;

struct Context {
  FitProblem& problem;
  double fscale;
  bool started = false;
  double best_cost = std::numeric_limits<double>::infinity();
  int failed = 0;
  std::string last_failure, fatal;
};

std::vector<double> to_std(const gsl_vector* v) {
  std::vector<double> out(v->size);
  for (std::size_t i = 0; i < v->size; ++i) out[i] = gsl_vector_get(v, i);
  return out;
}

int residual_cb(const gsl_vector* x, void* params, gsl_vector* f) {
  auto& c = *static_cast<Context*>(params);
  try {
    std::vector<double> F;
    std::string why;
    if (c.problem.model_forces(to_std(x), F, why)) {
      double cost = 0;
      for (std::size_t i = 0; i < F.size(); ++i) {
        const double r = (F[i] - c.problem.force()[i]) / c.fscale;
        gsl_vector_set(f, i, r);
        cost += r * r;
      }
      c.best_cost = std::min(c.best_cost, cost);
      return GSL_SUCCESS;
    }
    c.last_failure = why;
  } catch (const std::exception& e) {
    c.last_failure = e.what();
  } catch (...) {
    c.last_failure = "unknown exception";
  }
  ++c.failed;
  if (!c.started) {
    c.fatal = "the start curve failed: " + c.last_failure;
    return GSL_EBADFUNC;
  }
  const double n = static_cast<double>(f->size);
  const double penalty = 10 * std::sqrt(std::max(c.best_cost / n, 1.0));
  gsl_vector_set_all(f, penalty);
  return GSL_SUCCESS;
}

int jacobian_cb(const gsl_vector* x, void* params, gsl_matrix* J) {
  auto& c = *static_cast<Context*>(params);
  try {
    std::vector<std::vector<double>> dF;
    std::string why;
    if (!c.problem.jacobian(to_std(x), dF, why)) {
      c.fatal = "the Jacobian failed: " + why;
      return GSL_EBADFUNC;
    }
    for (std::size_t i = 0; i < dF.size(); ++i)
      for (std::size_t j = 0; j < dF[i].size(); ++j) gsl_matrix_set(J, i, j, dF[i][j] / c.fscale);
    return GSL_SUCCESS;
  } catch (const std::exception& e) {
    c.fatal = std::string("the Jacobian failed: ") + e.what();
  } catch (...) {
    c.fatal = "the Jacobian failed: unknown exception";
  }
  return GSL_EBADFUNC;
}

struct WorkspaceFree {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct VectorFree {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};

/// GSL's default handler aborts the process. It is turned off once, for the whole process, and
/// never restored: the handler is a process-wide global, and toggling it around each fit would
/// race between fits running in parallel threads (afmshell fit DIR/). Every GSL call here
/// returns its status, which is checked.
void gsl_errors_as_status() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

std::vector<std::vector<double>> to_rows(const gsl_matrix* J, double scale) {
  std::vector<std::vector<double>> out(J->size1, std::vector<double>(J->size2));
  for (std::size_t i = 0; i < J->size1; ++i)
    for (std::size_t j = 0; j < J->size2; ++j) out[i][j] = gsl_matrix_get(J, i, j) * scale;
  return out;
}

} // namespace

std::vector<double> internal_stderr(const std::vector<std::vector<double>>& J, const std::vector<double>& r) {
  const std::size_t n = J.size(), p = n ? J[0].size() : 0;
  if (n <= p || p == 0) return {};
  Eigen::MatrixXd A(n, p);
  double rss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < p; ++j) A(i, j) = J[i][j];
    rss += r[i] * r[i];
  }
  const Eigen::MatrixXd JtJ = A.transpose() * A;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(JtJ);
  const auto& l = eig.eigenvalues();
  if (!(l.minCoeff() > 1e-14 * l.maxCoeff())) return {};
  const Eigen::MatrixXd C = rss / static_cast<double>(n - p) * JtJ.inverse();
  std::vector<double> s(p);
  for (std::size_t j = 0; j < p; ++j) s[j] = std::sqrt(C(j, j));
  return s;
}

LmOutcome levenberg_marquardt(FitProblem& problem, std::vector<double> x0, int max_iterations,
                              const std::function<void(int, double)>& on_iteration, double stall_rss) {
  gsl_errors_as_status();
  const std::size_t n = problem.rows(), p = problem.size();
  double fscale = 0;
  for (double f : problem.force()) fscale = std::max(fscale, std::abs(f));
  if (!(fscale > 0)) fscale = 1;
  Context ctx{problem, fscale, false, std::numeric_limits<double>::infinity(), 0, {}, {}};

  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residual_cb;
  fdf.df = jacobian_cb;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &ctx;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = gsl_multifit_nlinear_trs_lm;
  params.scale = gsl_multifit_nlinear_scale_more;
  params.solver = gsl_multifit_nlinear_solver_qr;
  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceFree> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p));
  std::unique_ptr<gsl_vector, VectorFree> x(gsl_vector_alloc(p));
  LmOutcome out;
  out.x = x0;
  if (!w || !x) {
    out.reason = "GSL could not allocate the workspace";
    return out;
  }
  for (std::size_t j = 0; j < p; ++j) gsl_vector_set(x.get(), j, x0[j]);

  auto finish = [&](std::string status, std::string reason) {
    out.status = std::move(status);
    out.reason = std::move(reason);
    out.x = to_std(w->x);
    out.failed_curves = ctx.failed;
    out.J = to_rows(w->J, fscale);
    out.F.resize(n);
    for (std::size_t i = 0; i < n; ++i) out.F[i] = gsl_vector_get(w->f, i) * fscale + problem.force()[i];
    if (ctx.failed > 0 && out.status != "converged")
      out.reason += " (" + std::to_string(ctx.failed) + " trial curves failed, the last: " + ctx.last_failure + ")";
    return out;
  };

  if (const int s = gsl_multifit_nlinear_init(x.get(), &fdf, w.get()); s != GSL_SUCCESS) {
    out.reason = ctx.fatal.empty() ? std::string("GSL: ") + gsl_strerror(s) : ctx.fatal;
    out.failed_curves = ctx.failed;
    return out;
  }
  ctx.started = true;
  auto cost_of = [&] {
    double c = 0;
    for (std::size_t i = 0; i < n; ++i) c += gsl_vector_get(w->f, i) * gsl_vector_get(w->f, i);
    return c;
  };
  // The Gauss-Newton step from the current point, in its standard errors: the distance to the
  // minimum the current J and f predict (infinite when J^T J is singular).
  auto predicted_step_in_sigma = [&] {
    const std::vector<std::vector<double>> J = to_rows(w->J, 1.0);
    const std::vector<double> r = to_std(w->f);
    const std::vector<double> se = internal_stderr(J, r);
    if (se.empty()) return std::numeric_limits<double>::infinity();
    Eigen::MatrixXd A(n, p);
    Eigen::VectorXd b(n);
    for (std::size_t i = 0; i < n; ++i) {
      b(i) = -r[i];
      for (std::size_t j = 0; j < p; ++j) A(i, j) = J[i][j];
    }
    const Eigen::VectorXd dx = (A.transpose() * A).ldlt().solve(A.transpose() * b);
    double worst = 0;
    for (std::size_t j = 0; j < p; ++j) worst = std::max(worst, std::abs(dx(j)) / se[j]);
    return worst;
  };
  // The drop of sum r^2 the linearised model promises from the current point to its minimum,
  // r^T J (J^T J)^-1 J^T r (infinite when J^T J is singular: nothing can be promised).
  auto predicted_gain = [&] {
    const std::vector<std::vector<double>> J = to_rows(w->J, 1.0);
    const std::vector<double> r = to_std(w->f);
    Eigen::MatrixXd A(n, p);
    Eigen::VectorXd b(n);
    for (std::size_t i = 0; i < n; ++i) {
      b(i) = -r[i];
      for (std::size_t j = 0; j < p; ++j) A(i, j) = J[i][j];
    }
    const Eigen::MatrixXd N = A.transpose() * A;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(N);
    if (ldlt.info() != Eigen::Success || internal_stderr(J, r).empty()) return std::numeric_limits<double>::infinity();
    const Eigen::VectorXd g = A.transpose() * b;
    return double(g.dot(ldlt.solve(g)));
  };
  const char* at_minimum = "the Gauss-Newton step from the result is below 0.01 of every standard error";
  double cost = cost_of();
  double step_sigma = predicted_step_in_sigma();
  if (step_sigma <= kStepInSigma) return finish("converged", at_minimum);
  double recent_gain[3] = {0.0, 0.0, 0.0};
  for (int it = 1; it <= max_iterations; ++it) {
    const int s = gsl_multifit_nlinear_iterate(w.get());
    if (s == GSL_ENOPROG) {
      if (step_sigma <= 10 * kStepInSigma)
        return finish("converged", "no step lowers chi^2 further (15 tries) and the Gauss-Newton step is below 0.1 "
                                   "standard errors");
      return finish("not-converged", "no step lowers chi^2 (15 tries)");
    }
    if (s != GSL_SUCCESS)
      return finish("failed", ctx.fatal.empty() ? std::string("GSL: ") + gsl_strerror(s) : ctx.fatal);
    out.iterations = it;
    const double new_cost = cost_of();
    if (on_iteration) on_iteration(it, std::sqrt(new_cost / static_cast<double>(n)) * fscale);
    step_sigma = predicted_step_in_sigma();
    if (step_sigma <= kStepInSigma) return finish("converged", at_minimum);
    if (new_cost <= 1e-24 * static_cast<double>(n)) return finish("converged", "the residual vanishes");
    int info = 0;
    if (gsl_multifit_nlinear_test(1e-10, 1e-10, 0.0, &info, w.get()) == GSL_SUCCESS)
      return finish("converged", info == 1 ? "step below 1e-10 of the parameters" : "gradient below 1e-10");
    if (cost - new_cost <= 1e-12 * cost) return finish("converged", "chi^2 changed by less than 1e-12 relative");
    // A parameter running to where it has no effect (k_c -> infinity in its logarithm) lowers
    // chi^2 by ever less while its standard error grows with it: stop when three iterations
    // together gain less than 1e-6 of chi^2 (1e-4 of one standard deviation's worth at n = 100).
    recent_gain[it % 3] = cost - new_cost;
    if (it >= 3 && recent_gain[0] + recent_gain[1] + recent_gain[2] <= 1e-6 * new_cost)
      return finish("converged", "chi^2 gained less than 1e-6 relative over three iterations (a parameter runs to "
                                 "where it has no effect)");
    // The caller's bar, in N^2 (the gains here are in the residuals' units, (F / fscale)^2):
    // the last three iterations together gained less than it, and the Gauss-Newton model of the
    // rest promises less than 10x it (a start that crawls while a linear parameter is far from
    // its minimum is not stopped: the model promises the whole drop).
    if (it >= 3 && stall_rss > 0 && (recent_gain[0] + recent_gain[1] + recent_gain[2]) * fscale * fscale <= stall_rss &&
        predicted_gain() * fscale * fscale <= 10 * stall_rss)
      return finish("converged", "chi^2 gained less than the caller's bar over three iterations and the Gauss-Newton "
                                 "model promises less than 10x it (a gain below what the noise lets any test see)");
    cost = new_cost;
  }
  return finish("not-converged", "max_iterations (" + std::to_string(max_iterations) + ") reached");
}

} // namespace afm::analysis::detail
