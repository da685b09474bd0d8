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
// With IntegratorSettings::batch_segments the batch entry points integrate the N segments of a
// pass as one ODE: segment i's s = s_a + tau (s_b - s_a) for tau in [0, 1], so
// d y_i / d tau = (s_b - s_a) f(s, y_i), one vector of N n components (batch_rhs_cb). The
// combined Jacobian is block diagonal, so the sensitivity with respect to component j of every
// segment's start at once holds, in block i, segment i's column j: the n + n_params sensitivity
// vectors of a single segment suffice (batch_sens_cb). Every norm is the largest block's WRMS
// norm, so each segment passes its own error test as if integrated alone.
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "shooting/segment_integrator.hpp"

namespace afm::shooting {
namespace {

struct Callbacks {
  const SegmentProblem* problem = nullptr;
  mutable Eigen::MatrixXd J, Jp;
  std::string last_error;
  /// Batch passes: the segments of the combined ODE, and the last one whose right-hand side failed.
  const std::vector<SegmentSpan>* spans = nullptr;
  int failed_segment = -1;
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

/// The combined ODE of a batch: block i of v is segment i's state at s = s_a + tau (s_b - s_a).
int batch_rhs_cb(sunrealtype tau, N_Vector v, N_Vector vdot, void* data) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    const int n = cb->problem->n_states();
    const double* y = N_VGetArrayPointer(v);
    double* ydot = N_VGetArrayPointer(vdot);
    const auto& spans = *cb->spans;
    for (size_t i = 0; i < spans.size(); ++i) {
      const double L = spans[i].s_b - spans[i].s_a;
      double* out = ydot + n * static_cast<std::ptrdiff_t>(i);
      const int st = cb->problem->rhs(spans[i].s_a + tau * L, y + n * static_cast<std::ptrdiff_t>(i), out);
      if (st != 0) {
        cb->failed_segment = static_cast<int>(i);
        return st;
      }
      for (int j = 0; j < n; ++j) out[j] *= L;
    }
    return 0;
  } catch (...) {
    return -1;
  }
}

/// Sensitivities of the combined ODE: block i of yS[k] is d y_i / d x_k of segment i alone.
int batch_sens_cb(int Ns, sunrealtype tau, N_Vector v, N_Vector, N_Vector* yS, N_Vector* ySdot, void* data,
                  N_Vector, N_Vector) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    const int n = cb->problem->n_states();
    const double* y = N_VGetArrayPointer(v);
    const auto& spans = *cb->spans;
    for (size_t i = 0; i < spans.size(); ++i) {
      const double L = spans[i].s_b - spans[i].s_a;
      const std::ptrdiff_t off = n * static_cast<std::ptrdiff_t>(i);
      const int st = cb->problem->jacobian(spans[i].s_a + tau * L, y + off, cb->J.data(), cb->Jp.data());
      if (st != 0) {
        cb->failed_segment = static_cast<int>(i);
        return st;
      }
      for (int k = 0; k < Ns; ++k) {
        Eigen::Map<const Eigen::VectorXd> Yk(N_VGetArrayPointer(yS[k]) + off, n);
        Eigen::Map<Eigen::VectorXd> out(N_VGetArrayPointer(ySdot[k]) + off, n);
        out.noalias() = L * (cb->J * Yk);
        if (k >= n) out += L * cb->Jp.col(k - n);
      }
    }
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

/// The same norm for each of nvec vectors (CVODES's norms of the sensitivity vectors).
template <int B>
int block_max_wrms_array(int nvec, N_Vector* X, N_Vector* W, sunrealtype* norms) {
  for (int k = 0; k < nvec; ++k) norms[k] = block_max_wrms<B>(X[k], W[k]);
  return 0;
}

using WrmsNorm = sunrealtype (*)(N_Vector, N_Vector);
using WrmsNormArray = int (*)(int, N_Vector*, N_Vector*, sunrealtype*);

template <int... B>
std::pair<WrmsNorm, WrmsNormArray> block_max_wrms_norm(int n, std::integer_sequence<int, B...>) {
  static constexpr WrmsNorm table[] = {block_max_wrms<B + 1>...};
  static constexpr WrmsNormArray arrays[] = {block_max_wrms_array<B + 1>...};
  if (n < 1 || n > static_cast<int>(sizeof...(B))) throw std::invalid_argument("CVODES: a block of " + std::to_string(n) + " states is not supported (1 to 16)");
  return {table[n - 1], arrays[n - 1]};
}

/// Installs the largest block's norm in x's operations. N_VClone copies a vector's operations,
/// so this must precede CVodeInit and the solvers' creation, which clone their work vectors
/// from x (the vector-array form is the norm of the sensitivities, fused or not).
void use_block_max_wrms(N_Vector x, int n) {
  const auto [norm, arrays] = block_max_wrms_norm(n, std::make_integer_sequence<int, 16>{});
  x->ops->nvwrmsnorm = norm;
  x->ops->nvwrmsnormvectorarray = arrays;
}

/// Groups of segments to integrate together, from each segment's steps when integrated alone.
/// A group G costs about max_{i in G} steps_i (a + b |G|), a being a step's own work on the
/// vector and b one segment's right-hand sides, against sum steps_i (a + b) for its segments one
/// after the other: a pole segment that needs 30x the others' steps runs alone. The best groups
/// are runs of the segments ordered by their steps; dynamic programming over the runs.
std::vector<std::vector<size_t>> step_groups(const std::vector<long>& steps, double a_over_b) {
  const size_t N = steps.size();
  std::vector<size_t> order(N);
  for (size_t i = 0; i < N; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return steps[x] < steps[y]; });
  std::vector<double> best(N + 1, 0.0);
  std::vector<size_t> from(N + 1, 0);
  for (size_t j = 1; j <= N; ++j) {
    best[j] = -1.0;
    for (size_t i = 0; i < j; ++i) {
      const double c = best[i] + static_cast<double>(steps[order[j - 1]]) * (a_over_b + static_cast<double>(j - i));
      if (best[j] < 0.0 || c < best[j]) {
        best[j] = c;
        from[j] = i;
      }
    }
  }
  std::vector<std::vector<size_t>> groups;
  for (size_t j = N; j > 0; j = from[j]) groups.emplace_back(order.begin() + from[j], order.begin() + j);
  return groups;
}

/// RAII owner of one CVODES memory and everything attached to it.
class CvodesMemory {
 public:
  /// augmented: the n_sens sensitivities ride in the state vector (augmented_cb), Adams only.
  /// blocks > 0: a batch of that many segments as one ODE in tau (batch_rhs_cb), Adams only.
  CvodesMemory(int n, int n_sens, int n_quad, Multistep method, const IntegratorSettings& set, Callbacks* cb,
               bool augmented = false, int blocks = 0)
      : n_(n), ns_(n_sens), nq_(n_quad), blocks_(blocks), augmented_(augmented) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    const int nv = augmented ? n * (1 + n_sens) : n * std::max(1, blocks);
    y_ = N_VNew_Serial(nv, ctx_);
    // Fused vector kernels (linear combinations, scale-add of several vectors in one call):
    // CVODES's internal vectors are cloned from y_ and inherit them; on 7-element vectors the
    // per-call overhead of the separate operations is a large part of a step.
    N_VEnableFusedOps_Serial(y_, SUNTRUE);
    // CVODES's error and convergence tests with sensitivities take the largest of the blocks'
    // weighted RMS norms (N_VWrmsNorm of its sensitivity wrapper): the same norm for the
    // augmented vector's blocks, and for a batch's segments.
    if (augmented || blocks > 0) use_block_max_wrms(y_, n);
    atol_ = N_VNew_Serial(nv, ctx_);
    N_VConst(0.0, y_);
    const bool adams = method == Multistep::Adams || augmented || blocks > 0;
    mem_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx_);
    check(CVodeInit(mem_, augmented ? augmented_cb : blocks > 0 ? batch_rhs_cb : rhs_cb, 0.0, y_), "CVodeInit");
    const auto atol = [&](int i) { return set.atol.empty() ? set.rtol : set.atol[static_cast<size_t>(i)]; };
    // d y_i / d x_k is of size atol_i / atol_k: the sensitivities' tolerances are scaled so.
    const auto atol_sens = [&](int k, int i) { return atol(i) / (k < n ? atol(k) / set.rtol : 1.0); };
    if (augmented) {
      for (int k = 0; k <= n_sens; ++k)
        for (int i = 0; i < n; ++i) NV_Ith_S(atol_, n * k + i) = k == 0 ? atol(i) : atol_sens(k - 1, i);
    } else {
      for (int b = 0; b < nv; b += n)
        for (int i = 0; i < n; ++i) NV_Ith_S(atol_, b + i) = atol(i);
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
      check(CVodeSensInit(mem_, ns_, CV_SIMULTANEOUS, blocks > 0 ? batch_sens_cb : sens_cb, yS_), "CVodeSensInit");
      if (adams) {
        NLSsens_ = SUNNonlinSol_FixedPointSens(ns_ + 1, y_, 0, ctx_);
        check(CVodeSetNonlinearSolverSensSim(mem_, NLSsens_), "CVodeSetNonlinearSolverSensSim");
        check(CVodeSetNonlinConvCoef(mem_, set.sensitivity_nonlin_coef), "CVodeSetNonlinConvCoef");
      }
      for (int k = 0; k < ns_; ++k)
        for (int b = 0; b < nv; b += n)
          for (int i = 0; i < n; ++i) NV_Ith_S(abstolS_[k], b + i) = atol_sens(k, i);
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
  int blocks() const { return blocks_; }
  bool augmented() const { return augmented_; }
  void* mem() const { return mem_; }
  N_Vector y() const { return y_; }
  N_Vector* yS() const { return yS_; }
  N_Vector yQ() const { return yQ_; }

 private:
  static void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string("CVODES set-up failed in ") + what);
  }
  int n_, ns_, nq_, blocks_;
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
    CVodeSetMaxNumSteps(m.mem(), settings_.max_steps);
    CVodeSetMinStep(m.mem(), collapsed_step(s_a, s_b));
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

  SegmentResult integrate_states_batch(const SegmentProblem& p, const std::vector<SegmentSpan>& spans,
                                       const std::vector<Eigen::VectorXd>& y0,
                                       std::vector<Eigen::VectorXd>& y_end) override {
    if (!settings_.batch_segments || settings_.state_method != Multistep::Adams || spans.empty())
      return SegmentIntegrator::integrate_states_batch(p, spans, y0, y_end);
    y_end.resize(spans.size());
    const auto alone = [&](size_t i) {
      const BudgetScope scope(span_budget_, spans[i].max_steps);
      return integrate_state(p, spans[i].s_a, spans[i].s_b, y0[i], y_end[i]);
    };
    const auto together = [&](const std::vector<size_t>& g) {
      std::vector<SegmentSpan> sp;
      std::vector<Eigen::VectorXd> y0g, yg;
      for (size_t i : g) {
        sp.push_back(spans[i]);
        y0g.push_back(y0[i]);
      }
      const SegmentResult r = combined_states(p, sp, y0g, yg);
      if (r.status == 0)
        for (size_t k = 0; k < g.size(); ++k) y_end[g[k]] = yg[k];
      return r;
    };
    return grouped(spans.size(), alone, together);
  }

  SegmentResult integrate_sensitivities_batch(const SegmentProblem& p, const std::vector<SegmentSpan>& spans,
                                              const std::vector<Eigen::VectorXd>& y0,
                                              std::vector<Eigen::VectorXd>& y_end,
                                              std::vector<Eigen::MatrixXd>& Phi) override {
    if (settings_.batch_sensitivities && settings_.sensitivity_method == Multistep::Adams &&
        !settings_.augmented_sensitivities && !spans.empty()) {
      SegmentResult r = combined_sensitivities(p, spans, y0, y_end, Phi);
      if (r.status == 0) {
        set_groups({all_segments(spans.size())}, spans.size()); // no steps of each
        r.segment_steps.assign(spans.size(), r.steps);
      }
      return r;
    }
    // one segment after the other; their steps set the residual passes' groups
    y_end.resize(spans.size());
    Phi.resize(spans.size());
    const SegmentResult total = one_after_another(spans.size(), [&](size_t i) {
      const BudgetScope scope(span_budget_, spans[i].max_steps);
      return integrate_sensitivities(p, spans[i].s_a, spans[i].s_b, y0[i], y_end[i], Phi[i]);
    });
    if (total.status != 0) return total;
    set_groups(step_groups(total.segment_steps, kStepCostRatio), spans.size());
    return total;
  }

 private:
  static std::vector<size_t> all_segments(size_t N) {
    std::vector<size_t> g(N);
    for (size_t i = 0; i < N; ++i) g[i] = i;
    return g;
  }
  void set_groups(std::vector<std::vector<size_t>> g, size_t N) {
    groups_ = std::move(g);
    groups_size_ = N;
  }
  /// A residual pass in groups: step_groups of the segments' steps in the last Jacobian pass,
  /// which integrates them alone (all in one group after a batched Jacobian pass). Before a
  /// solver's first Jacobian pass, its first residual pass runs the segments alone to count their
  /// steps and is then repeated in the groups they give, so that every residual pass is a grouped
  /// one: a pass alone is ~20x less accurate, and a solver that only evaluates residuals (the
  /// perturbed models of sim::curve_derivatives, whose residuals are differenced) must not mix
  /// the two, nor be slowed by a pole segment that needs 30x the others' steps in one group.
  template <class Alone, class Together>
  SegmentResult grouped(size_t N, Alone alone, Together together) {
    SegmentResult total;
    if (groups_size_ != N) {
      total = one_after_another(N, alone);
      if (total.status != 0) return total;
      set_groups(step_groups(total.segment_steps, kStepCostRatio), N);
      if (groups_.size() == N) return total; // every segment alone: that was the pass
    }
    total.segment_steps.assign(N, 0);
    for (const auto& g : groups_) {
      SegmentResult r = g.size() == 1 ? alone(g[0]) : together(g);
      total.steps += r.steps;
      if (r.status != 0) {
        r.segment = g.size() == 1 ? static_cast<int>(g[0]) : r.segment >= 0 ? static_cast<int>(g[static_cast<size_t>(r.segment)]) : -1;
        r.steps = total.steps;
        r.segment_steps.clear();
        return r;
      }
      for (size_t i : g) total.segment_steps[i] = r.steps;
    }
    return total;
  }
  /// a / b of step_groups for the residual passes: a state step alone 2.4 us, each further
  /// segment in a batch ~0.8 us (docs/benchmarks.md, issue 9 fourth round).
  static constexpr double kStepCostRatio = 2.0;

  /// A batch as one ODE (Adams only: BDF's dense Newton matrix would be of the whole batch).
  SegmentResult combined_states(const SegmentProblem& p, const std::vector<SegmentSpan>& spans,
                                const std::vector<Eigen::VectorXd>& y0, std::vector<Eigen::VectorXd>& y_end) {
    const int n = p.n_states(), N = static_cast<int>(spans.size());
    prepare(p, &spans);
    auto& mp = batch_state_[N];
    if (!mp || mp->n() != n)
      mp = std::make_unique<CvodesMemory>(n, 0, 0, Multistep::Adams, residual_settings(), &cb_, false, N);
    CvodesMemory& m = *mp;
    double* v = N_VGetArrayPointer(m.y());
    for (int i = 0; i < N; ++i) Eigen::Map<Eigen::VectorXd>(v + n * i, n) = y0[static_cast<size_t>(i)];
    SegmentResult res;
    if (CVodeReInit(m.mem(), 0.0, m.y()) < 0) return fail(res, -1, spans[0].s_a, "CVODES re-initialisation failed");
    if (!run_batch(m, spans, res)) return res;
    y_end.resize(spans.size());
    for (int i = 0; i < N; ++i) y_end[static_cast<size_t>(i)] = Eigen::Map<const Eigen::VectorXd>(v + n * i, n);
    return res;
  }

  SegmentResult combined_sensitivities(const SegmentProblem& p, const std::vector<SegmentSpan>& spans,
                                       const std::vector<Eigen::VectorXd>& y0, std::vector<Eigen::VectorXd>& y_end,
                                       std::vector<Eigen::MatrixXd>& Phi) {
    const int n = p.n_states(), ns = n + p.n_params(), N = static_cast<int>(spans.size());
    prepare(p, &spans);
    auto& mp = batch_sens_[N];
    if (!mp || mp->n() != n || mp->ns() != ns)
      mp = std::make_unique<CvodesMemory>(n, ns, 0, Multistep::Adams, settings_, &cb_, false, N);
    CvodesMemory& m = *mp;
    double* v = N_VGetArrayPointer(m.y());
    for (int i = 0; i < N; ++i) Eigen::Map<Eigen::VectorXd>(v + n * i, n) = y0[static_cast<size_t>(i)];
    // the start-state columns: e_k in every block at once (each segment's identity)
    for (int k = 0; k < ns; ++k) {
      N_VConst(0.0, m.yS()[k]);
      if (k < n)
        for (int i = 0; i < N; ++i) NV_Ith_S(m.yS()[k], n * i + k) = 1.0;
    }
    SegmentResult res;
    if (CVodeReInit(m.mem(), 0.0, m.y()) < 0 || CVodeSensReInit(m.mem(), CV_SIMULTANEOUS, m.yS()) < 0)
      return fail(res, -1, spans[0].s_a, "CVODES re-initialisation failed");
    if (!run_batch(m, spans, res)) return res;
    sunrealtype t = 1.0;
    CVodeGetSens(m.mem(), &t, m.yS());
    y_end.resize(spans.size());
    Phi.resize(spans.size());
    for (int i = 0; i < N; ++i) {
      const auto is = static_cast<size_t>(i);
      y_end[is] = Eigen::Map<const Eigen::VectorXd>(v + n * i, n);
      Phi[is].resize(n, ns);
      for (int k = 0; k < ns; ++k) Phi[is].col(k) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(m.yS()[k]) + n * i, n);
    }
    return res;
  }

  void prepare(const SegmentProblem& p, const std::vector<SegmentSpan>* spans = nullptr) {
    cb_.problem = &p;
    cb_.J.resize(p.n_states(), p.n_states());
    cb_.Jp.resize(p.n_states(), std::max(1, p.n_params()));
    cb_.last_error.clear();
    cb_.spans = spans;
    cb_.failed_segment = -1;
  }
  /// The batch's CVode call over tau in [0, 1]. On failure, the segment: the one whose right-hand
  /// side failed last, or else (error-test, convergence, step-count failures) the one with the
  /// largest weighted local error; s_fail is in that segment's s.
  bool run_batch(CvodesMemory& m, const std::vector<SegmentSpan>& spans, SegmentResult& res) {
    CVodeSetStopTime(m.mem(), 1.0);
    // one step sequence for all: the largest budget, and the smallest of the segments'
    // collapse guards in tau
    long budget = 0;
    bool bounded = true;
    double h_min = 1.0;
    for (const SegmentSpan& sp : spans) {
      if (sp.max_steps > 0) budget = std::max(budget, sp.max_steps);
      else bounded = false;
      h_min = std::min(h_min, collapsed_step(sp.s_a, sp.s_b) / std::abs(sp.s_b - sp.s_a));
    }
    CVodeSetMaxNumSteps(m.mem(), step_budget(settings_, bounded ? budget : 0));
    CVodeSetMinStep(m.mem(), h_min);
    sunrealtype tau = 0.0;
    const int flag = CVode(m.mem(), 1.0, m.y(), &tau, CV_NORMAL);
    long steps = 0;
    CVodeGetNumSteps(m.mem(), &steps);
    res.steps = steps;
    if (flag >= 0) return true;
    int seg = cb_.failed_segment;
    const int n = m.n();
    if (seg < 0 && steps > 0) {
      N_Vector ele = N_VClone(m.y()), ew = N_VClone(m.y());
      if (CVodeGetEstLocalErrors(m.mem(), ele) == CV_SUCCESS && CVodeGetErrWeights(m.mem(), ew) == CV_SUCCESS) {
        N_VProd(ele, ew, ele);
        const double* e = N_VGetArrayPointer(ele);
        double worst = -1.0;
        for (size_t i = 0; i < spans.size(); ++i) {
          const double b = Eigen::Map<const Eigen::VectorXd>(e + n * static_cast<std::ptrdiff_t>(i), n).squaredNorm();
          if (b > worst) { worst = b; seg = static_cast<int>(i); }
        }
      }
      N_VDestroy(ele);
      N_VDestroy(ew);
    }
    const SegmentSpan& sp = spans[static_cast<size_t>(std::max(seg, 0))];
    fail(res, status_of(flag), sp.s_a + tau * (sp.s_b - sp.s_a),
         "segment " + std::to_string(seg) + ", tau = " + std::to_string(tau) + ": " +
             (cb_.last_error.empty() ? "integration failed" : cb_.last_error));
    res.segment = seg;
    return false;
  }
  /// One CVode call from s_a (just re-initialised) to exactly s_b; the step count and, on
  /// failure, status, place and reason go into res.
  bool run_to_end(CvodesMemory& m, double s_a, double s_b, SegmentResult& res) {
    CVodeSetStopTime(m.mem(), s_b);
    CVodeSetMaxNumSteps(m.mem(), step_budget(settings_, span_budget_));
    CVodeSetMinStep(m.mem(), collapsed_step(s_a, s_b));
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
  std::map<int, std::unique_ptr<CvodesMemory>> batch_state_, batch_sens_; ///< by group size
  std::vector<std::vector<size_t>> groups_; ///< of the residual passes, for groups_size_ segments
  size_t groups_size_ = 0;
};

} // namespace

std::unique_ptr<SegmentIntegrator> make_cvodes_integrator(const IntegratorSettings& settings) {
  return std::make_unique<CvodesIntegrator>(settings);
}

} // namespace afm::shooting
