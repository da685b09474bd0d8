#include "shooting/kinsol_newton.hpp"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace afm::shooting {
namespace {

/// What KINSOL's callbacks reach through user_data (and the linear solver's content).
struct Bridge {
  NewtonSystem* sys = nullptr;
  NewtonFactorisation* factors = nullptr;
  NewtonReport* report = nullptr;
  bool allow_stale = false; ///< the first set-up of this attempt may use cached data
  Eigen::VectorXd x, F;     ///< the last residual evaluation
  bool have_F = false;
  Eigen::MatrixXd J;
  std::string last_error;
  double divergence_factor = 0.0; ///< NewtonSettings::divergence_factor
  double start_norm = -1.0;       ///< ||F||_max at the attempt's guess (kept with a factor only)
  /// Attempt 1 below the tolerance (NewtonSettings::reuse_target): the best iterate so far; the
  /// first iteration under fnormtol that gains less than polish_reduction ends the attempt there.
  double tolerance = 0.0;         ///< fnormtol; 0: no polishing
  double polish_reduction = 1.0;  ///< NewtonSettings::polish_reduction
  double best_norm = -1.0;
  Eigen::VectorXd x_best;
  bool polished = false;          ///< the attempt ended at x_best, converged
  /// Good-Broyden updates of the factorised inverse since the last set-up (NewtonSettings::broyden)
  bool broyden = false;
  bool have_previous = false;
  Eigen::VectorXd x_previous, F_previous; ///< the iterate of the last linear solve
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> updates; ///< (v, s): H <- (I + v s^T) H

  /// H r: the LU's solve, then the rank-one factors in the order they were made.
  Eigen::VectorXd apply_inverse(const Eigen::VectorXd& r) const {
    Eigen::VectorXd z = factors->lu.solve(r);
    for (const auto& [v, s] : updates) z += v * s.dot(z);
    return z;
  }
  /// The secant pair (s, y) of the last two iterates updates H so that H y = s.
  void broyden_update() {
    if (have_previous) {
      const Eigen::VectorXd s = x - x_previous;
      const Eigen::VectorXd Hy = apply_inverse(F - F_previous);
      const double d = s.dot(Hy);
      if (std::isfinite(d) && std::abs(d) > 1e-14 * s.squaredNorm()) updates.emplace_back((s - Hy) / d, s);
    }
    x_previous = x;
    F_previous = F;
    have_previous = true;
  }
};

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

Eigen::Map<const Eigen::VectorXd> view(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<Eigen::Index>(N_VGetLength(v))};
}

int residual_cb(N_Vector u, N_Vector f, void* data) {
  auto* b = static_cast<Bridge*>(data);
  try {
    b->x = view(u);
    const int st = b->sys->residual(b->x, b->F);
    if (b->report) ++b->report->residuals;
    b->have_F = (st == 0);
    if (st != 0) return st;
    if (!b->F.allFinite()) return 1;
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(f), b->F.size()) = b->F;
    if (b->tolerance <= 0.0 && b->divergence_factor <= 0.0) return 0;
    const double norm = b->F.cwiseAbs().maxCoeff();
    if (b->tolerance > 0.0) {
      if (b->best_norm >= 0.0 && b->best_norm <= b->tolerance && norm > b->polish_reduction * b->best_norm) {
        b->polished = true; // converged at x_best; fatal to KINSOL, which returns at once
        return -1;
      }
      if (b->best_norm < 0.0 || norm < b->best_norm) {
        b->best_norm = norm;
        b->x_best = b->x;
      }
    }
    if (b->divergence_factor > 0.0) {
      if (b->start_norm < 0.0) {
        b->start_norm = norm;
      } else if (norm > b->divergence_factor * b->start_norm) {
        // fatal to this attempt: KINSOL returns at once (a recoverable code would make it retry)
        b->last_error = "diverging: the residual grew to " + fmt(norm / b->start_norm) + " times its value at the guess";
        return -1;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    b->last_error = e.what();
    return -1;
  } catch (...) {
    return -1;
  }
}

/// KINSOL's Jacobian call: forms the Jacobian (fresh or from cached data) and factorises it
/// into the bridge's factorisation; the dense SUNMatrix KINSOL hands over stays unused.
int jacobian_cb(N_Vector u, N_Vector, SUNMatrix, void* data, N_Vector, N_Vector) {
  auto* b = static_cast<Bridge*>(data);
  try {
    const bool fresh = !(b->allow_stale && b->sys->has_cached_jacobian());
    b->allow_stale = false;
    const Eigen::VectorXd x = view(u);
    if (int st = b->sys->jacobian(x, fresh, b->J)) return st;
    if (b->report) ++(fresh ? b->report->jacobians : b->report->stale_jacobians);
    if (!b->J.allFinite()) return 1;
    NewtonFactorisation& fz = *b->factors;
    fz.lu.compute(b->J);
    b->updates.clear();
    b->have_previous = false;
    fz.valid = std::isfinite(fz.lu.rcond()) && fz.lu.rcond() > 1e-18;
    return fz.valid ? 0 : 1;
  } catch (const std::exception& e) {
    b->last_error = e.what();
    return -1;
  } catch (...) {
    return -1;
  }
}

// The linear solver: the factorisation made in jacobian_cb, applied.
SUNLinearSolver_Type ls_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
int ls_setup(SUNLinearSolver, SUNMatrix) { return 0; }
int ls_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  auto* br = static_cast<Bridge*>(S->content);
  if (!br->factors->valid) return SUNLS_PACKAGE_FAIL_REC;
  Eigen::Map<Eigen::VectorXd> out(N_VGetArrayPointer(x), N_VGetLength(x));
  // Without a line search KINSOL solves at the iterate of its last residual (br->x, br->F).
  if (br->broyden && br->have_F) {
    br->broyden_update();
    out = br->apply_inverse(view(b));
  } else {
    out = br->factors->lu.solve(view(b));
  }
  return SUNLS_SUCCESS;
}
int ls_free(SUNLinearSolver S) {
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return 0;
}

void error_cb(int, const char*, const char* function, char* msg, void* data) {
  // a reason the callbacks gave (an exception, a runaway) stays first
  std::string& e = static_cast<Bridge*>(data)->last_error;
  e = e.empty() ? std::string(function) + ": " + msg : e + "; " + function + ": " + msg;
}

struct KinsolHandles {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector u = nullptr, scale = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  ~KinsolHandles() {
    if (mem) KINFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (u) N_VDestroy(u);
    if (scale) N_VDestroy(scale);
    if (ctx) SUNContext_Free(&ctx);
  }
};

struct Attempt {
  int strategy = KIN_NONE;
  int max_iterations = 12;
  int setup_interval = 1; ///< KINSetMaxSetupCalls
  bool stale_start = false;
  double tolerance_factor = 1.0; ///< KINSOL's fnormtol is this times NewtonSettings::fnormtol
};

/// One KINSOL run.
path::SolveSummary kinsol_attempt(NewtonSystem& sys, Eigen::VectorXd& x, const NewtonSettings& s, const Attempt& a,
                                  NewtonFactorisation& factors, NewtonReport* report) {
  path::SolveSummary out;
  const auto n = static_cast<sunindextype>(x.size());
  Bridge bridge;
  bridge.sys = &sys;
  bridge.factors = &factors;
  bridge.report = report;
  bridge.allow_stale = a.stale_start;
  bridge.divergence_factor = s.divergence_factor;
  bridge.broyden = s.broyden && a.strategy == KIN_NONE && a.setup_interval > 1;
  if (a.tolerance_factor < 1.0) {
    bridge.tolerance = s.fnormtol;
    bridge.polish_reduction = s.polish_reduction;
  }
  KinsolHandles h;
  if (SUNContext_Create(nullptr, &h.ctx) != 0) {
    out.message = "SUNContext_Create failed";
    return out;
  }
  h.u = N_VNew_Serial(n, h.ctx);
  h.scale = N_VNew_Serial(n, h.ctx);
  N_VConst(1.0, h.scale);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(h.u), x.size()) = x;
  h.mem = KINCreate(h.ctx);
  h.A = SUNDenseMatrix(n, n, h.ctx);
  h.LS = SUNLinSolNewEmpty(h.ctx);
  if (!h.mem || !h.A || !h.LS || KINInit(h.mem, residual_cb, h.u) != KIN_SUCCESS) {
    out.message = "KINSOL set-up failed";
    return out;
  }
  h.LS->content = &bridge;
  h.LS->ops->gettype = ls_type;
  h.LS->ops->setup = ls_setup;
  h.LS->ops->solve = ls_solve;
  h.LS->ops->free = ls_free;
  KINSetUserData(h.mem, &bridge);
  KINSetErrHandlerFn(h.mem, error_cb, &bridge);
  KINSetInfoHandlerFn(h.mem, nullptr, nullptr);
  KINSetLinearSolver(h.mem, h.LS, h.A);
  KINSetJacFn(h.mem, jacobian_cb);
  KINSetMaxSetupCalls(h.mem, a.setup_interval);
  // Residual monitoring at every iteration: a fresh Jacobian as soon as an iteration leaves
  // more than refresh_reduction of ||F||. With monitoring off, KINSOL would set up the Jacobian
  // at every iteration whatever the interval.
  KINSetMaxSubSetupCalls(h.mem, 1);
  KINSetResMonConstValue(h.mem, s.refresh_reduction);
  KINSetMaxNewtonStep(h.mem, s.max_newton_step);
  KINSetFuncNormTol(h.mem, a.tolerance_factor * s.fnormtol);
  KINSetScaledStepTol(h.mem, s.scsteptol);
  KINSetNumMaxIters(h.mem, a.max_iterations);
  const int flag = KINSol(h.mem, h.u, a.strategy, h.scale, h.scale);

  long iters = 0;
  sunrealtype fnorm = 0;
  KINGetNumNonlinSolvIters(h.mem, &iters);
  KINGetFuncNorm(h.mem, &fnorm);
  out.iterations = static_cast<int>(iters);
  const Eigen::VectorXd sol = bridge.polished ? bridge.x_best : Eigen::VectorXd(view(h.u));
  // The residual max-norm at the returned point decides, whatever the flag says.
  const double rmax =
      bridge.polished ? bridge.best_norm
      : bridge.have_F && bridge.x.size() == sol.size() && (sol - bridge.x).cwiseAbs().maxCoeff() == 0.0
          ? bridge.F.cwiseAbs().maxCoeff()
          : fnorm;
  out.residual = rmax;
  // KINSOL can stop with "step too small" or a failed line search at a point whose residual
  // already meets the tolerance within accept_factor (a start that was converged to begin
  // with, or a residual at the integration noise floor): accept it.
  const bool stalled_converged =
      (flag == KIN_LINESEARCH_NONCONV || flag == KIN_STEP_LT_STPTOL || flag == KIN_MAXITER_REACHED);
  out.ok = (flag >= 0 || stalled_converged || bridge.polished) && std::isfinite(rmax) && rmax <= s.accept_factor * s.fnormtol && sol.allFinite();
  if (out.ok) {
    x = sol;
    out.message = "converged";
    if (rmax > s.fnormtol) out.flags |= path::kSolveLoosened;
  } else {
    out.message = "KINSOL flag " + std::to_string(flag) + " after " + std::to_string(iters) +
                  " iterations, scaled residual " + fmt(rmax) +
                  (bridge.last_error.empty() ? "" : " (" + bridge.last_error + ")");
  }
  return out;
}

} // namespace

path::SolveSummary kinsol_solve(NewtonSystem& sys, Eigen::VectorXd& x, const NewtonSettings& s,
                                NewtonFactorisation& factors, NewtonReport* report) {
  int spent = 0;
  std::string before;
  // 1. Modified Newton from cached data: on a continuation step the segment propagators of the
  //    previous point are close to this point's, and a residual pass costs a tenth of a
  //    Jacobian pass.
  if (s.reuse_jacobian && sys.has_cached_jacobian()) {
    Eigen::VectorXd trial = x;
    const Attempt a{KIN_NONE, s.reuse_iterations, s.reuse_setup_interval, true, s.reuse_target};
    path::SolveSummary r = kinsol_attempt(sys, trial, s, a, factors, report);
    if (r.ok) {
      x = trial;
      return r;
    }
    spent += r.iterations;
    before = "; modified Newton before: " + r.message;
  }
  // 2. Full Newton steps: the line search's merit ||F||_2 rises on the first step of many
  //    continuation steps (the matching residuals jump before they fall) and its backtracking
  //    then costs 5-10x the iterations.
  if (s.full_steps_first) {
    Eigen::VectorXd trial = x;
    const Attempt a{KIN_NONE, std::min(s.max_iterations, s.full_step_iterations), 1, false};
    path::SolveSummary r = kinsol_attempt(sys, trial, s, a, factors, report);
    r.iterations += spent;
    if (r.ok) {
      x = trial;
      return r;
    }
    if (!s.line_search_last) {
      r.message = "full Newton steps: " + r.message + before;
      return r;
    }
    spent = r.iterations;
    before += "; full Newton steps before: " + r.message;
  }
  // 3. The line search, from the same guess.
  const Attempt a{KIN_LINESEARCH, s.max_iterations, 1, false};
  path::SolveSummary r = kinsol_attempt(sys, x, s, a, factors, report);
  r.iterations += spent;
  if (!r.ok) r.message += before;
  return r;
}

} // namespace afm::shooting
