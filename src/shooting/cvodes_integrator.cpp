// CVODES implementation of SegmentIntegrator. Three CVODES memories, each re-initialised per
// segment: states alone (residual passes), states with quadratures (observables), states with
// forward sensitivities (Jacobian passes) with an analytic sensitivity right-hand side
// (ySdot_i = J yS_i + df/dparam_i) and errors in the sensitivities controlled
// (SUNDIALS-NOTES.md pitfalls 1 and 2). Adams-Moulton with fixed-point iteration is the
// default for all three: the shell equations are not stiff at the step sizes rtol = 1e-8 needs
// (their fundamental solutions grow and decay like exp(+-s/l_B) over many steps), and BDF,
// limited to order 5, takes 3-4x the steps (docs/benchmarks.md). BDF (a setting) uses Newton
// with the dense direct solver and the problem's analytic Jacobian.
// With IntegratorSettings::augmented_sensitivities the Adams Jacobian pass integrates the
// states and the sensitivity vectors as one vector (augmented_cb) under the largest block's
// weighted RMS norm, the norm of CVODES's simultaneous corrector with sensitivity error
// control: the same method without the forward-sensitivity module's per-vector operations on
// ten 7-element vectors, which cost more than the right-hand side.
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "shooting/segment_integrator.hpp"

namespace afm::shooting {
namespace {

struct Callbacks {
  const SegmentProblem* problem = nullptr;
  mutable Eigen::MatrixXd J, Jp;
  std::string last_error;
};

int rhs_cb(sunrealtype s, N_Vector y, N_Vector ydot, void* data) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    return cb->problem->rhs(s, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (...) {
    return -1;
  }
}

int jac_cb(sunrealtype s, N_Vector y, N_Vector, SUNMatrix Jm, void* data, N_Vector, N_Vector, N_Vector) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    const int n = cb->problem->n_states();
    const int st = cb->problem->jacobian(s, N_VGetArrayPointer(y), cb->J.data(), cb->Jp.data());
    if (st != 0) return st;
    for (int j = 0; j < n; ++j) {
      sunrealtype* col = SUNDenseMatrix_Column(Jm, j);
      for (int i = 0; i < n; ++i) col[i] = cb->J(i, j);
    }
    return 0;
  } catch (...) {
    return -1;
  }
}

int sens_cb(int Ns, sunrealtype s, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* data,
            N_Vector, N_Vector) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    const int n = cb->problem->n_states();
    const int st = cb->problem->jacobian(s, N_VGetArrayPointer(y), cb->J.data(), cb->Jp.data());
    if (st != 0) return st;
    for (int k = 0; k < Ns; ++k) {
      Eigen::Map<const Eigen::VectorXd> v(N_VGetArrayPointer(yS[k]), n);
      Eigen::Map<Eigen::VectorXd> out(N_VGetArrayPointer(ySdot[k]), n);
      out.noalias() = cb->J * v;
      if (k >= n) out += cb->Jp.col(k - n);
    }
    return 0;
  } catch (...) {
    return -1;
  }
}

/// The states with their sensitivities as one vector (y, Y_0, ..., Y_{ns-1}), Y_k = d y / d x_k:
/// y' = f, Y_k' = J Y_k (+ df/dparam_{k-n} for the parameter columns), f, J and the parameter
/// derivatives from one dual-number evaluation.
int augmented_cb(sunrealtype s, N_Vector v, N_Vector vdot, void* data) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    const int n = cb->problem->n_states();
    const int ns = n + cb->problem->n_params();
    const double* y = N_VGetArrayPointer(v);
    double* ydot = N_VGetArrayPointer(vdot);
    const int st = cb->problem->rhs_jacobian(s, y, ydot, cb->J.data(), cb->Jp.data());
    if (st != 0) return st;
    Eigen::Map<const Eigen::MatrixXd> Y(y + n, n, ns);
    Eigen::Map<Eigen::MatrixXd> Ydot(ydot + n, n, ns);
    Ydot.noalias() = cb->J * Y;
    Ydot.rightCols(ns - n) += cb->Jp.leftCols(ns - n);
    return 0;
  } catch (...) {
    return -1;
  }
}

int quad_cb(sunrealtype s, N_Vector y, N_Vector q, void* data) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    return cb->problem->integrands(s, N_VGetArrayPointer(y), N_VGetArrayPointer(q));
  } catch (...) {
    return -1;
  }
}

void error_cb(int, const char*, const char* function, char* msg, void* data) {
  static_cast<Callbacks*>(data)->last_error = std::string(function) + ": " + msg;
}

/// The weighted RMS norm of a vector of blocks of B components: the largest block's.
template <int B>
sunrealtype block_max_wrms(N_Vector x, N_Vector w) {
  const sunindextype len = N_VGetLength(x);
  const sunrealtype* xd = N_VGetArrayPointer(x);
  const sunrealtype* wd = N_VGetArrayPointer(w);
  sunrealtype worst = 0.0;
  for (sunindextype b = 0; b + B <= len; b += B) {
    sunrealtype sum = 0.0;
    for (int i = 0; i < B; ++i) {
      const sunrealtype p = xd[b + i] * wd[b + i];
      sum += p * p;
    }
    worst = std::max(worst, std::sqrt(sum / B));
  }
  return worst;
}

using WrmsNorm = sunrealtype (*)(N_Vector, N_Vector);

template <int... B>
WrmsNorm block_max_wrms_norm(int n, std::integer_sequence<int, B...>) {
  static constexpr WrmsNorm table[] = {block_max_wrms<B + 1>...};
  if (n < 1 || n > static_cast<int>(sizeof...(B))) throw std::invalid_argument("CVODES: a block of " + std::to_string(n) + " states is not supported (1 to 16)");
  return table[n - 1];
}

WrmsNorm block_max_wrms_norm(int n) { return block_max_wrms_norm(n, std::make_integer_sequence<int, 16>{}); }

/// RAII owner of one CVODES memory and everything attached to it.
class CvodesMemory {
 public:
  /// augmented: the n_sens sensitivities ride in the state vector (augmented_cb), Adams only.
  CvodesMemory(int n, int n_sens, int n_quad, Multistep method, const IntegratorSettings& set, Callbacks* cb,
               bool augmented = false)
      : n_(n), ns_(n_sens), nq_(n_quad), augmented_(augmented) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    const int nv = augmented ? n * (1 + n_sens) : n;
    y_ = N_VNew_Serial(nv, ctx_);
    // Fused vector kernels (linear combinations, scale-add of several vectors in one call):
    // CVODES's internal vectors are cloned from y_ and inherit them; on 7-element vectors the
    // per-call overhead of the separate operations is a large part of a step.
    N_VEnableFusedOps_Serial(y_, SUNTRUE);
    atol_ = N_VNew_Serial(nv, ctx_);
    N_VConst(0.0, y_);
    const bool adams = method == Multistep::Adams || augmented;
    mem_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx_);
    check(CVodeInit(mem_, augmented ? augmented_cb : rhs_cb, 0.0, y_), "CVodeInit");
    const auto atol = [&](int i) { return set.atol.empty() ? set.rtol : set.atol[static_cast<size_t>(i)]; };
    // d y_i / d x_k is of size atol_i / atol_k: the sensitivities' tolerances are scaled so.
    const auto atol_sens = [&](int k, int i) { return atol(i) / (k < n ? atol(k) / set.rtol : 1.0); };
    if (augmented) {
      for (int k = 0; k <= n_sens; ++k)
        for (int i = 0; i < n; ++i) NV_Ith_S(atol_, n * k + i) = k == 0 ? atol(i) : atol_sens(k - 1, i);
      // CVODES's error and convergence tests with sensitivities take the largest of the blocks'
      // weighted RMS norms (N_VWrmsNorm of its sensitivity wrapper): the same norm here.
      y_->ops->nvwrmsnorm = block_max_wrms_norm(n);
    } else {
      for (int i = 0; i < n; ++i) NV_Ith_S(atol_, i) = atol(i);
    }
    check(CVodeSVtolerances(mem_, set.rtol, atol_), "CVodeSVtolerances");
    check(CVodeSetUserData(mem_, cb), "CVodeSetUserData");
    check(CVodeSetErrHandlerFn(mem_, error_cb, cb), "CVodeSetErrHandlerFn");
    check(CVodeSetMaxNumSteps(mem_, set.max_steps), "CVodeSetMaxNumSteps");
    if (set.max_order > 0) check(CVodeSetMaxOrd(mem_, set.max_order), "CVodeSetMaxOrd");
    if (adams) {
      NLS_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      check(CVodeSetNonlinearSolver(mem_, NLS_), "CVodeSetNonlinearSolver");
      if (augmented) check(CVodeSetNonlinConvCoef(mem_, set.sensitivity_nonlin_coef), "CVodeSetNonlinConvCoef");
    } else {
      A_ = SUNDenseMatrix(n, n, ctx_);
      LS_ = SUNLinSol_Dense(y_, A_, ctx_);
      check(CVodeSetLinearSolver(mem_, LS_, A_), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(mem_, jac_cb), "CVodeSetJacFn");
    }
    if (ns_ > 0 && !augmented) {
      yS_ = N_VCloneVectorArray(ns_, y_);
      abstolS_ = N_VCloneVectorArray(ns_, y_);
      for (int k = 0; k < ns_; ++k) N_VConst(0.0, yS_[k]);
      check(CVodeSensInit(mem_, ns_, CV_SIMULTANEOUS, sens_cb, yS_), "CVodeSensInit");
      if (adams) {
        NLSsens_ = SUNNonlinSol_FixedPointSens(ns_ + 1, y_, 0, ctx_);
        check(CVodeSetNonlinearSolverSensSim(mem_, NLSsens_), "CVodeSetNonlinearSolverSensSim");
        check(CVodeSetNonlinConvCoef(mem_, set.sensitivity_nonlin_coef), "CVodeSetNonlinConvCoef");
      }
      for (int k = 0; k < ns_; ++k)
        for (int i = 0; i < n; ++i) NV_Ith_S(abstolS_[k], i) = atol_sens(k, i);
      check(CVodeSensSVtolerances(mem_, set.rtol, abstolS_), "CVodeSensSVtolerances");
      check(CVodeSetSensErrCon(mem_, SUNTRUE), "CVodeSetSensErrCon");
    }
    if (nq_ > 0) {
      yQ_ = N_VNew_Serial(nq_, ctx_);
      N_VConst(0.0, yQ_);
      check(CVodeQuadInit(mem_, quad_cb, yQ_), "CVodeQuadInit");
      check(CVodeSetQuadErrCon(mem_, SUNTRUE), "CVodeSetQuadErrCon");
      check(CVodeQuadSStolerances(mem_, set.rtol, 1e-14), "CVodeQuadSStolerances");
    }
  }
  ~CvodesMemory() {
    if (yS_) N_VDestroyVectorArray(yS_, ns_);
    if (abstolS_) N_VDestroyVectorArray(abstolS_, ns_);
    if (yQ_) N_VDestroy(yQ_);
    CVodeFree(&mem_);
    if (NLS_) SUNNonlinSolFree(NLS_);
    if (NLSsens_) SUNNonlinSolFree(NLSsens_);
    if (LS_) SUNLinSolFree(LS_);
    if (A_) SUNMatDestroy(A_);
    N_VDestroy(y_);
    N_VDestroy(atol_);
    SUNContext_Free(&ctx_);
  }
  CvodesMemory(const CvodesMemory&) = delete;
  CvodesMemory& operator=(const CvodesMemory&) = delete;

  int n() const { return n_; }
  int ns() const { return ns_; }
  int nq() const { return nq_; }
  bool augmented() const { return augmented_; }
  void* mem() const { return mem_; }
  N_Vector y() const { return y_; }
  N_Vector* yS() const { return yS_; }
  N_Vector yQ() const { return yQ_; }

 private:
  static void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string("CVODES set-up failed in ") + what);
  }
  int n_, ns_, nq_;
  bool augmented_ = false;
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr, atol_ = nullptr, yQ_ = nullptr;
  N_Vector* yS_ = nullptr;
  N_Vector* abstolS_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  SUNNonlinearSolver NLS_ = nullptr, NLSsens_ = nullptr;
};

/// CVODES's flag -> SegmentResult status. The model's domain exits are recoverable: CVODES
/// returns them, after its own retries, as the repeated or unrecoverable recoverable-failure
/// flags; step-count, error-test and convergence failures mean the segment's start is far from
/// a solution, which Newton can back off from too. A right-hand side that returned < 0, or a
/// set-up error, is fatal.
int status_of(int flag) {
  switch (flag) {
    case CV_RHSFUNC_FAIL:
    case CV_SRHSFUNC_FAIL:
    case CV_QRHSFUNC_FAIL:
    case CV_MEM_NULL:
    case CV_ILL_INPUT:
    case CV_NO_MALLOC:
    case CV_NO_SENS:
    case CV_NO_QUAD:
    case CV_MEM_FAIL:
      return -1;
    default:
      return flag < 0 ? 1 : 0;
  }
}

class CvodesIntegrator final : public SegmentIntegrator {
 public:
  explicit CvodesIntegrator(IntegratorSettings s) : settings_(std::move(s)) {}

  SegmentResult integrate_sensitivities(const SegmentProblem& p, double s_a, double s_b,
                                        const Eigen::VectorXd& y0, Eigen::VectorXd& y_end,
                                        Eigen::MatrixXd& Phi) override {
    const int n = p.n_states(), ns = n + p.n_params();
    prepare(p);
    const bool augmented = settings_.sensitivity_method == Multistep::Adams && settings_.augmented_sensitivities;
    if (!sens_ || sens_->n() != n || sens_->ns() != ns || sens_->augmented() != augmented)
      sens_ = std::make_unique<CvodesMemory>(n, ns, 0, settings_.sensitivity_method, settings_, &cb_, augmented);
    CvodesMemory& m = *sens_;
    SegmentResult res;
    if (augmented) {
      // (y0, identity for the start state's columns, zero for the parameters')
      double* v = N_VGetArrayPointer(m.y());
      std::fill(v, v + n * (1 + ns), 0.0);
      for (int i = 0; i < n; ++i) {
        v[i] = y0[i];
        v[n * (1 + i) + i] = 1.0;
      }
      if (CVodeReInit(m.mem(), s_a, m.y()) < 0) return fail(res, -1, s_a, "CVODES re-initialisation failed");
    } else {
      for (int i = 0; i < n; ++i) NV_Ith_S(m.y(), i) = y0[i];
      for (int k = 0; k < ns; ++k) {
        N_VConst(0.0, m.yS()[k]);
        if (k < n) NV_Ith_S(m.yS()[k], k) = 1.0;
      }
      if (CVodeReInit(m.mem(), s_a, m.y()) < 0 || CVodeSensReInit(m.mem(), CV_SIMULTANEOUS, m.yS()) < 0)
        return fail(res, -1, s_a, "CVODES re-initialisation failed");
    }
    if (!run_to_end(m, s_a, s_b, res)) return res;
    y_end.resize(n);
    Phi.resize(n, ns);
    if (augmented) {
      const double* v = N_VGetArrayPointer(m.y());
      y_end = Eigen::Map<const Eigen::VectorXd>(v, n);
      Phi = Eigen::Map<const Eigen::MatrixXd>(v + n, n, ns);
      return res;
    }
    sunrealtype t = s_b;
    CVodeGetSens(m.mem(), &t, m.yS());
    for (int i = 0; i < n; ++i) y_end[i] = NV_Ith_S(m.y(), i);
    for (int k = 0; k < ns; ++k)
      for (int i = 0; i < n; ++i) Phi(i, k) = NV_Ith_S(m.yS()[k], i);
    return res;
  }

  SegmentResult integrate_state(const SegmentProblem& p, double s_a, double s_b, const Eigen::VectorXd& y0,
                                Eigen::VectorXd& y_end) override {
    const int n = p.n_states();
    prepare(p);
    if (!state_ || state_->n() != n)
      state_ = std::make_unique<CvodesMemory>(n, 0, 0, settings_.state_method, residual_settings(), &cb_);
    CvodesMemory& m = *state_;
    for (int i = 0; i < n; ++i) NV_Ith_S(m.y(), i) = y0[i];
    SegmentResult res;
    if (CVodeReInit(m.mem(), s_a, m.y()) < 0) return fail(res, -1, s_a, "CVODES re-initialisation failed");
    if (!run_to_end(m, s_a, s_b, res)) return res;
    y_end.resize(n);
    for (int i = 0; i < n; ++i) y_end[i] = NV_Ith_S(m.y(), i);
    return res;
  }

  SegmentResult integrate_observe(const SegmentProblem& p, double s_a, double s_b,
                                  const Eigen::VectorXd& y0, const std::vector<double>& samples,
                                  Eigen::MatrixXd& states, Eigen::VectorXd& q) override {
    const int n = p.n_states(), nq = p.n_quadratures();
    prepare(p);
    if (!obs_ || obs_->n() != n || obs_->nq() != nq)
      obs_ = std::make_unique<CvodesMemory>(n, 0, nq, settings_.state_method, residual_settings(), &cb_);
    CvodesMemory& m = *obs_;
    for (int i = 0; i < n; ++i) NV_Ith_S(m.y(), i) = y0[i];
    N_VConst(0.0, m.yQ());
    SegmentResult res;
    if (CVodeReInit(m.mem(), s_a, m.y()) < 0 || CVodeQuadReInit(m.mem(), m.yQ()) < 0)
      return fail(res, -1, s_a, "CVODES re-initialisation failed");
    CVodeSetStopTime(m.mem(), s_b);
    states.resize(static_cast<Eigen::Index>(samples.size()), n);
    sunrealtype t = s_a;
    const double dir = s_b >= s_a ? 1.0 : -1.0;
    for (size_t j = 0; j <= samples.size(); ++j) {
      const double tout = j < samples.size() ? samples[j] : s_b;
      if (dir * (tout - t) > 0) {
        const int flag = CVode(m.mem(), tout, m.y(), &t, CV_NORMAL);
        if (flag < 0) return fail(res, status_of(flag), t, cb_.last_error);
      }
      if (j < samples.size())
        for (int i = 0; i < n; ++i) states(static_cast<Eigen::Index>(j), i) = NV_Ith_S(m.y(), i);
    }
    CVodeGetQuad(m.mem(), &t, m.yQ());
    q.resize(nq);
    for (int i = 0; i < nq; ++i) q[i] = NV_Ith_S(m.yQ(), i);
    long steps = 0;
    CVodeGetNumSteps(m.mem(), &steps);
    res.steps = steps;
    return res;
  }

 private:
  void prepare(const SegmentProblem& p) {
    cb_.problem = &p;
    cb_.J.resize(p.n_states(), p.n_states());
    cb_.Jp.resize(p.n_states(), std::max(1, p.n_params()));
    cb_.last_error.clear();
  }
  /// One CVode call from s_a (just re-initialised) to exactly s_b; the step count and, on
  /// failure, status, place and reason go into res.
  bool run_to_end(CvodesMemory& m, double s_a, double s_b, SegmentResult& res) {
    CVodeSetStopTime(m.mem(), s_b);
    sunrealtype t = s_a;
    const int flag = CVode(m.mem(), s_b, m.y(), &t, CV_NORMAL);
    long steps = 0;
    CVodeGetNumSteps(m.mem(), &steps);
    res.steps = steps;
    if (flag < 0) {
      fail(res, status_of(flag), t, cb_.last_error);
      return false;
    }
    return true;
  }
  static SegmentResult fail(SegmentResult& r, int status, double s, const std::string& why) {
    r.status = status;
    r.s_fail = s;
    r.message = why.empty() ? "integration failed" : why;
    return r;
  }

  /// The tolerances of the passes without sensitivities (residuals, observables): tighter than
  /// the Jacobian pass's by state_tolerance_ratio.
  IntegratorSettings residual_settings() const {
    IntegratorSettings r = settings_;
    r.rtol *= settings_.state_tolerance_ratio;
    for (double& a : r.atol) a *= settings_.state_tolerance_ratio;
    return r;
  }

  IntegratorSettings settings_;
  Callbacks cb_;
  std::unique_ptr<CvodesMemory> state_, sens_, obs_;
};

} // namespace

std::unique_ptr<SegmentIntegrator> make_cvodes_integrator(const IntegratorSettings& settings) {
  return std::make_unique<CvodesIntegrator>(settings);
}

} // namespace afm::shooting
