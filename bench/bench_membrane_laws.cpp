// Micro-benchmark of the membrane tensions (issue 10, item 3), tau_s + tau_phi per call: the
// written-out dW/dlambda the solvers use, dW_dl_from_energy (nested dual part for double and
// Dual<1>, W's second derivatives composed by the chain rule for Dual<N>) and the nested dual
// part for every type, for the scalar types the solvers call them with: double (FEM output, pole
// series), Dual<1> (the stretch's Newton), Dual<9> (the shooting Jacobian). Also the whole
// shooting right-hand side on Dual<9> with the written-out law. CPU time of the thread.
// Measured 2026-12-16 (loaded machine, CPU time): Mooney-Rivlin Dual<9> 230 / 800 / 275 ns,
// Dual<1> 70 / 70 / 31 ns; the right-hand side 610 ns with the written-out law, 1150 ns with
// dW_dl_from_energy in its place: the written-out forms stay.
//   build/bench/bench_membrane_laws [calls]
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/case_file.hpp"
#include "model/dual.hpp"
#include "model/model.hpp"
#include "shooting/shell_equations.hpp"

using namespace afm;

namespace {

/// dW/dl from energy() as model::MembraneLaw::dW_dl_from_energy takes it.
struct FromEnergy {
  const model::MembraneLaw& law;
  template <class T> T tension_s(const T& l1, const T& l2) const { return law.tension_s_from_energy(l1, l2); }
  template <class T> T tension_phi(const T& l1, const T& l2) const { return law.tension_phi_from_energy(l1, l2); }
};

/// The other way to take dW/dl from energy(): one dual part over T for every T (nested duals).
struct Nested {
  const model::MembraneLaw& law;
  template <int K, class T> T dW_dl(const T& l1, const T& l2) const {
    using D = Dual<1, T>;
    return K == 0 ? law.energy(D::variable(l1, 0), D(l2)).d[0] : law.energy(D(l1), D::variable(l2, 0)).d[0];
  }
  template <class T> T tension_s(const T& l1, const T& l2) const { return dW_dl<0>(l1, l2) / l2; }
  template <class T> T tension_phi(const T& l1, const T& l2) const { return dW_dl<1>(l1, l2) / l1; }
};

template <class T> T make(double v, int k) {
  if constexpr (std::is_same_v<T, double>) {
    (void)k;
    return v;
  } else {
    return T::variable(v, k % static_cast<int>(T().d.size()));
  }
}

volatile double sink = 0;

/// CPU time of this thread [ns]: the machine is shared, wall time would count the others' work.
double cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

/// ns per call of tau_s + tau_phi over a grid of stretches.
template <class T, class Law> double time_tensions(const Law& law, long calls) {
  T acc(0.0);
  const double t0 = cpu_ns();
  for (long i = 0; i < calls; ++i) {
    const double a = 0.8 + 0.4 * static_cast<double>(i % 97) / 97.0;
    const double b = 0.8 + 0.4 * static_cast<double>(i % 89) / 89.0;
    const T l1 = make<T>(a, 0), l2 = make<T>(b, 1);
    acc = acc + law.tension_s(l1, l2) + law.tension_phi(l1, l2);
  }
  const double ns = cpu_ns() - t0;
  sink = value_of(acc);
  return ns / static_cast<double>(calls);
}

/// ns per call of the shooting right-hand side on Dual<9> at a point of the unloaded sphere.
double time_rhs(const model::Model& m, long calls) {
  using D = Dual<shooting::N_STATES + shooting::N_PARAMS>;
  const double s0 = 0.7;
  double y[shooting::N_STATES] = {std::sin(s0), 1.0 + std::cos(s0), s0, 0.0, 0.0, 0.0, 1.0};
  D yd[shooting::N_STATES], dy[shooting::N_STATES];
  for (int i = 0; i < shooting::N_STATES; ++i) yd[i] = D::variable(y[i], i);
  const D p = D::variable(0.0, shooting::N_STATES), zcs = D::variable(2.2, shooting::N_STATES + 1);
  double acc = 0;
  const double t0 = cpu_ns();
  for (long i = 0; i < calls; ++i) {
    yd[shooting::NR].v = 1e-6 * static_cast<double>(i % 7);
    if (shooting::shell_rhs<D>(m, s0, yd, p, zcs, dy) == 0) acc += dy[shooting::NR].v;
  }
  const double ns = cpu_ns() - t0;
  sink = acc;
  return ns / static_cast<double>(calls);
}

const char* law_name(model::LawKind k) {
  switch (k) {
    case model::LawKind::NeoHookean: return "neo-Hookean";
    case model::LawKind::MooneyRivlin: return "Mooney-Rivlin";
    case model::LawKind::Skalak: return "Skalak";
    case model::LawKind::Hookean: return "Hookean";
  }
  return "?";
}

} // namespace

int main(int argc, char** argv) {
  const long calls = argc > 1 ? std::atol(argv[1]) : 2000000;
  std::printf("| law | scalar | dW_dl_from_energy [ns CPU] | from W, nested duals only [ns CPU] | written out (used) [ns CPU] |\n|---|---|---|---|---|\n");
  for (auto kind : {model::LawKind::NeoHookean, model::LawKind::MooneyRivlin, model::LawKind::Skalak,
                    model::LawKind::Hookean}) {
    model::MembraneLaw law;
    law.kind = kind;
    law.b = 0.5;
    law.C = 2.0;
    law.nu = 0.3;
    const FromEnergy derived{law};
    const Nested nested{law};
    auto row = [&](const char* scalar, double from_w, double nested_only, double written) {
      std::printf("| %s | %s | %.1f | %.1f | %.1f |\n", law_name(kind), scalar, from_w, nested_only, written);
    };
    row("double", time_tensions<double>(derived, calls), time_tensions<double>(nested, calls),
        time_tensions<double>(law, calls));
    row("Dual<1>", time_tensions<Dual<1>>(derived, calls), time_tensions<Dual<1>>(nested, calls),
        time_tensions<Dual<1>>(law, calls));
    row("Dual<9>", time_tensions<Dual<9>>(derived, calls / 4), time_tensions<Dual<9>>(nested, calls / 4),
        time_tensions<Dual<9>>(law, calls / 4));
  }
  const model::Model m =
      model::make_model(io::read_case(std::string(AFM_SOURCE_DIR) + "/cases/definity_fig7.toml"));
  std::printf("\nshooting right-hand side on Dual<9> (Definity, Mooney-Rivlin, written-out law): %.1f ns CPU per call\n",
              time_rhs(m, calls / 4));
}
