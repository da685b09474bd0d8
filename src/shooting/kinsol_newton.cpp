#include "shooting/kinsol_newton.hpp"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace afm::shooting {
namespace {

/// The residual and its Jacobian come from one integration pass; KINSOL asks for them in two
/// calls, so the Jacobian of the last residual evaluation is kept.
struct Bridge {
  const ResidualFunction* fn = nullptr;
  Eigen::VectorXd u_cached, F_cached;
  Eigen::MatrixXd J_cached;
  bool have_cache = false;
  std::string last_error;
  int evaluations = 0;
};

int residual_cb(N_Vector u, N_Vector f, void* data) {
  auto* b = static_cast<Bridge*>(data);
  try {
    const auto n = static_cast<Eigen::Index>(N_VGetLength(u));
    Eigen::Map<const Eigen::VectorXd> uv(N_VGetArrayPointer(u), n);
    b->u_cached = uv;
    const int st = (*b->fn)(b->u_cached, b->F_cached, &b->J_cached);
    ++b->evaluations;
    b->have_cache = (st == 0);
    if (st != 0) return st;
    if (!b->F_cached.allFinite()) return 1;
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(f), n) = b->F_cached;
    return 0;
  } catch (const std::exception& e) {
    b->last_error = e.what();
    return -1;
  } catch (...) {
    return -1;
  }
}

int jacobian_cb(N_Vector u, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector) {
  auto* b = static_cast<Bridge*>(data);
  try {
    const auto n = static_cast<Eigen::Index>(N_VGetLength(u));
    Eigen::Map<const Eigen::VectorXd> uv(N_VGetArrayPointer(u), n);
    if (!b->have_cache || (uv - b->u_cached).cwiseAbs().maxCoeff() != 0.0) {
      b->u_cached = uv;
      const int st = (*b->fn)(b->u_cached, b->F_cached, &b->J_cached);
      b->have_cache = (st == 0);
      if (st != 0) return st;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      sunrealtype* col = SUNDenseMatrix_Column(J, j);
      for (Eigen::Index i = 0; i < n; ++i) col[i] = b->J_cached(i, j);
    }
    return 0;
  } catch (...) {
    return -1;
  }
}

void error_cb(int, const char*, const char* function, char* msg, void* data) {
  static_cast<Bridge*>(data)->last_error = std::string(function) + ": " + msg;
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

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

} // namespace

/// One KINSOL run with the given global strategy (KIN_NONE: full Newton steps; KIN_LINESEARCH).
static path::SolveSummary kinsol_attempt(const ResidualFunction& fn, Eigen::VectorXd& u, const NewtonSettings& s,
                                  int strategy, int max_iterations) {
  path::SolveSummary out;
  const auto n = static_cast<sunindextype>(u.size());
  Bridge bridge;
  bridge.fn = &fn;
  KinsolHandles h;
  SUNContext_Create(nullptr, &h.ctx);
  h.u = N_VNew_Serial(n, h.ctx);
  h.scale = N_VNew_Serial(n, h.ctx);
  N_VConst(1.0, h.scale);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(h.u), u.size()) = u;
  h.mem = KINCreate(h.ctx);
  KINInit(h.mem, residual_cb, h.u);
  KINSetUserData(h.mem, &bridge);
  KINSetErrHandlerFn(h.mem, error_cb, &bridge);
  KINSetInfoHandlerFn(h.mem, nullptr, nullptr);
  h.A = SUNDenseMatrix(n, n, h.ctx);
  h.LS = SUNLinSol_Dense(h.u, h.A, h.ctx);
  KINSetLinearSolver(h.mem, h.LS, h.A);
  KINSetJacFn(h.mem, jacobian_cb);
  KINSetMaxSetupCalls(h.mem, 1);           // a fresh Jacobian every iteration
  KINSetMaxSubSetupCalls(h.mem, 1);
  KINSetMaxNewtonStep(h.mem, s.max_newton_step);
  KINSetFuncNormTol(h.mem, s.fnormtol);
  KINSetScaledStepTol(h.mem, s.scsteptol);
  KINSetNumMaxIters(h.mem, max_iterations);
  const int flag = KINSol(h.mem, h.u, strategy, h.scale, h.scale);

  long iters = 0;
  sunrealtype fnorm = 0;
  KINGetNumNonlinSolvIters(h.mem, &iters);
  KINGetFuncNorm(h.mem, &fnorm);
  out.iterations = static_cast<int>(iters);
  Eigen::VectorXd sol = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(h.u), u.size());
  // The residual max-norm at the returned point decides, whatever the flag says.
  const double rmax = bridge.have_cache && (sol - bridge.u_cached).cwiseAbs().maxCoeff() == 0.0
                          ? bridge.F_cached.cwiseAbs().maxCoeff()
                          : fnorm;
  out.residual = rmax;
  // KINSOL can stop with "step too small" or a failed line search at a point whose residual
  // already meets the tolerance within a factor 10 (a start that was converged to begin
  // with, or a residual at the integration noise floor): accept it.
  const bool stalled_converged =
      (flag == KIN_LINESEARCH_NONCONV || flag == KIN_STEP_LT_STPTOL || flag == KIN_MAXITER_REACHED);
  out.ok = (flag >= 0 || stalled_converged) && std::isfinite(rmax) && rmax <= 10.0 * s.fnormtol && sol.allFinite();
  if (out.ok) {
    u = sol;
    out.message = "converged";
  } else {
    out.message = "KINSOL flag " + std::to_string(flag) + " after " + std::to_string(iters) +
                  " iterations, scaled residual " + fmt(rmax) +
                  (bridge.last_error.empty() ? "" : " (" + bridge.last_error + ")");
  }
  return out;
}

path::SolveSummary kinsol_solve(const ResidualFunction& fn, Eigen::VectorXd& u, const NewtonSettings& s) {
  // Full Newton steps first: the line search's merit ||F||_2 rises on the first step of many
  // continuation steps (the matching residuals jump before they fall) and its backtracking
  // then costs 5-10x the iterations. Only when full steps fail, the line search, from the
  // same guess.
  if (s.full_steps_first) {
    Eigen::VectorXd trial = u;
    path::SolveSummary full = kinsol_attempt(fn, trial, s, KIN_NONE, std::min(s.max_iterations, s.full_step_iterations));
    if (full.ok) {
      u = trial;
      return full;
    }
    path::SolveSummary ls = kinsol_attempt(fn, u, s, KIN_LINESEARCH, s.max_iterations);
    ls.iterations += full.iterations;
    if (!ls.ok) ls.message += "; full Newton steps before: " + full.message;
    return ls;
  }
  return kinsol_attempt(fn, u, s, KIN_LINESEARCH, s.max_iterations);
}

} // namespace afm::shooting
