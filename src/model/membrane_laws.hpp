#pragma once
// Membrane constitutive laws as strain-energy densities per reference area, W(l1, l2),
// with l1 = lambda_s (meridional stretch) and l2 = lambda_phi (azimuthal stretch).
// Cauchy tensions follow as tau_s = (1/l2) dW/dl1, tau_phi = (1/l1) dW/dl2
// (FORMULATION.md section 3; the laws are those named after eqn (4) of the paper). dW/dl is
// written out per law for speed and checked against its derivation from W by dual numbers
// (dW_dl_from_energy) over a grid of stretches for every law (tests/test_membrane_laws.cpp).
//
// Normalisation: every law is scaled so that its small-strain area-dilatation modulus is
// chi, the tension scale of the dimensionless model (so chi = 1 here). Swapping laws at fixed
// chi keeps the small-strain stiffness; a fitted chi means the same for every law.
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include "model/case.hpp"
#include "model/dual.hpp"

namespace afm::model {

struct MembraneLaw {
  LawKind kind = LawKind::NeoHookean;
  double b = 0.0;   ///< Mooney-Rivlin parameter of the paper's family (b = 0: neo-Hookean)
  double C = 1.0;   ///< Skalak area parameter
  double nu = 0.5;  ///< Poisson ratio of the Hookean law
  /// Pre-stress (effects.prestretch, docs/effects.md): the reference sphere (radius R0) is the
  /// unloaded, inflated shell; its stress-free radius is R0 / prestretch. The stretches from the
  /// stress-free state are prestretch * l, and per reference area
  ///   W(l1, l2) = W_sf(prestretch l1, prestretch l2) / prestretch^2,
  /// so the Cauchy tensions are the stress-free law's at the total stretch. 1: stress-free.
  double prestretch = 1.0;

  /// Shear modulus G_s (in units of chi) that gives the law a unit area-dilatation modulus.
  double shear_modulus() const {
    switch (kind) {
      case LawKind::NeoHookean: return 1.0 / 3.0;
      case LawKind::MooneyRivlin: return 1.0 / (3.0 * (1.0 + b));
      case LawKind::Skalak: return 1.0 / (1.0 + 2.0 * C);
      case LawKind::Hookean: return (1.0 - nu) / (1.0 + nu); // G = E/(2(1+nu)), E = 2(1-nu)
    }
    return 0.0;
  }

  /// Small-strain 2-d Young's modulus (units of chi), the modulus Reissner's eqn (13) uses.
  double small_strain_youngs() const {
    const double nu_s = small_strain_poisson();
    return 2.0 * (1.0 - nu_s); // area modulus K = Y / (2 (1 - nu_s)) = 1
  }
  /// Small-strain 2-d Poisson ratio of the law.
  double small_strain_poisson() const {
    switch (kind) {
      case LawKind::NeoHookean:
      case LawKind::MooneyRivlin: return 0.5;
      case LawKind::Skalak: return C / (1.0 + C);
      case LawKind::Hookean: return nu;
    }
    return 0.5;
  }

  /// Strain-energy density W per reference area (with the pre-stretch, see `prestretch`).
  template <class T> T energy(const T& l1, const T& l2) const {
    if (prestretch == 1.0) return stress_free_energy(l1, l2);
    return stress_free_energy(prestretch * l1, prestretch * l2) / (prestretch * prestretch);
  }
  /// dW/dl1 (with the pre-stretch); dW/dl2 follows by the symmetry of every law here.
  template <class T> T dW_dl1(const T& l1, const T& l2) const {
    if (prestretch == 1.0) return stress_free_dW_dl1(l1, l2);
    return stress_free_dW_dl1(prestretch * l1, prestretch * l2) / prestretch;
  }

  /// Strain-energy density W_sf per stress-free area, of the stretches from the stress-free state.
  template <class T> T stress_free_energy(const T& l1, const T& l2) const {
    const double G = shear_modulus();
    switch (kind) {
      case LawKind::NeoHookean: {
        const T J2 = l1 * l1 * l2 * l2;
        return 0.5 * G * (l1 * l1 + l2 * l2 + 1.0 / J2 - 3.0);
      }
      case LawKind::MooneyRivlin: {
        const T J2 = l1 * l1 * l2 * l2;
        return 0.5 * G * ((l1 * l1 + l2 * l2 + 1.0 / J2 - 3.0) +
                          b * (J2 + 1.0 / (l1 * l1) + 1.0 / (l2 * l2) - 3.0));
      }
      case LawKind::Skalak: {
        const T I1 = l1 * l1 + l2 * l2 - 2.0;
        const T I2 = l1 * l1 * l2 * l2 - 1.0;
        return 0.25 * G * (I1 * I1 + 2.0 * I1 - 2.0 * I2 + C * I2 * I2);
      }
      case LawKind::Hookean: {
        const double Y = 2.0 * (1.0 - nu);
        const T e1 = l1 - 1.0, e2 = l2 - 1.0;
        return 0.5 * Y / (1.0 - nu * nu) * (e1 * e1 + e2 * e2 + 2.0 * nu * e1 * e2);
      }
    }
    return T(0.0);
  }

  /// dW_sf/dl1, written out per law; dW/dl2 follows by the symmetry of every law here:
  /// dW_dl2(l1, l2) = dW_dl1(l2, l1). Kept beside dW_dl_from_energy() because the shooting
  /// Jacobian's right-hand side on Dual<9> takes 1.9x longer with the derived form (610 against
  /// 1150 ns per call, Definity; bench/bench_membrane_laws); tests/test_membrane_laws.cpp holds
  /// the two together on a grid of stretches for every law.
  template <class T> T stress_free_dW_dl1(const T& l1, const T& l2) const {
    const double G = shear_modulus();
    switch (kind) {
      case LawKind::NeoHookean:
        return G * (l1 - 1.0 / (l1 * l1 * l1 * l2 * l2));
      case LawKind::MooneyRivlin:
        return G * ((l1 - 1.0 / (l1 * l1 * l1 * l2 * l2)) + b * (l1 * l2 * l2 - 1.0 / (l1 * l1 * l1)));
      case LawKind::Skalak: {
        const T I2 = l1 * l1 * l2 * l2 - 1.0;
        return G * l1 * (l1 * l1 - 1.0 + C * I2 * l2 * l2);
      }
      case LawKind::Hookean: {
        const double Y = 2.0 * (1.0 - nu);
        return Y / (1.0 - nu * nu) * ((l1 - 1.0) + nu * (l2 - 1.0));
      }
    }
    return T(0.0);
  }
  template <class T> T dW_dl2(const T& l1, const T& l2) const { return dW_dl1(l2, l1); }

  /// dW/dl_K (K = 0: l1, K = 1: l2) by forward differentiation of energy(), the reference the
  /// written-out dW_dl1 is checked against. T = double or Dual<1>: one dual part over T (nested).
  /// T = Dual<N>, N > 1: W's gradient and Hessian at the value point (energy on Dual<1, Dual<2>>),
  /// composed with T's N derivatives by the chain rule (2-3x faster than nesting over Dual<9>).
  template <int K, class T> T dW_dl_from_energy(const T& l1, const T& l2) const {
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, Dual<1>>) {
      using D = Dual<1, T>;
      return K == 0 ? energy(D::variable(l1, 0), D(l2)).d[0] : energy(D(l1), D::variable(l2, 0)).d[0];
    } else {
      using D2 = Dual<2>;
      using D = Dual<1, D2>;
      static_assert(std::is_same_v<T, Dual<static_cast<int>(std::tuple_size_v<decltype(T::d)>)>>,
                    "tensions are taken on double or Dual<N>");
      D a(D2::variable(l1.v, 0)), b(D2::variable(l2.v, 1));
      (K == 0 ? a : b).d[0] = D2(1.0);
      const D2 g = energy(a, b).d[0]; // dW/dl_K with its gradient in (l1, l2)
      T out(g.v);
      for (size_t i = 0; i < out.d.size(); ++i) out.d[i] = g.d[0] * l1.d[i] + g.d[1] * l2.d[i];
      return out;
    }
  }

  /// Meridional Cauchy tension tau_s = (1/l2) dW/dl1.
  template <class T> T tension_s(const T& l1, const T& l2) const { return dW_dl1(l1, l2) / l2; }
  /// Azimuthal Cauchy tension tau_phi = (1/l1) dW/dl2.
  template <class T> T tension_phi(const T& l1, const T& l2) const { return dW_dl2(l1, l2) / l1; }
  /// tau_s and tau_phi from dW_dl_from_energy(), for the checks.
  template <class T> T tension_s_from_energy(const T& l1, const T& l2) const { return dW_dl_from_energy<0>(l1, l2) / l2; }
  template <class T> T tension_phi_from_energy(const T& l1, const T& l2) const {
    return dW_dl_from_energy<1>(l1, l2) / l1;
  }

  /// Solves tension_s(l1, l2) = tau for l1 in [1e-3, 1e3] (double precision; Boost.Math's
  /// safeguarded Newton from `guess`, TOMS 748 on the bracket where the tension falls with l1).
  /// Returns false when no root is found; the caller turns that into a recoverable failure.
  /// dtau_dl1 (where given) receives d tension_s / d l1 at the root.
  bool stretch_s_for_tension(double tau, double l2, double guess, double& l1, double* dtau_dl1 = nullptr) const;
};

} // namespace afm::model
