#include "model/model.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace afm::model {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

Potential make_potential(const WallSpec& w, double chi, double R0, const std::string& section) {
  Potential p;
  p.kind = w.potential;
  switch (w.potential) {
    case PotentialKind::AttractiveRepulsive:
      require(w.w0 > 0, "[" + section + "] w0 must be > 0 for the attractive-repulsive potential");
      require(w.delta_a > 0, "[" + section + "] delta_a must be > 0 for the attractive-repulsive potential");
      p.W0 = w.w0 / chi;
      p.dA = w.delta_a / R0;
      p.delta_reg = 0.03 * p.dA;
      break;
    case PotentialKind::Hamaker:
      require(w.hamaker < 0, "[" + section + "] hamaker must be < 0 (eqn 2: A < 0 repels)");
      p.A = w.hamaker / (chi * R0 * R0);
      p.delta_reg = 1e-9;
      break;
    case PotentialKind::None: break;
  }
  return p;
}

/// The general tip of a paraboloid or ellipsoid cantilever, lengths / R0.
TipProfile make_tip(const WallSpec& w, double R0) {
  TipProfile t;
  if (w.shape == WallShape::Paraboloid) {
    require(w.tip_radius > 0, "[cantilever] tip_radius must be > 0 for a paraboloid tip");
    t.kind = TipProfile::Kind::Paraboloid;
    t.Rc = w.tip_radius / R0;
  } else if (w.shape == WallShape::Ellipsoid) {
    require(w.tip_semi_axis_radial > 0 && w.tip_semi_axis_vertical > 0,
            "[cantilever] tip_semi_axis_radial and tip_semi_axis_vertical must be > 0 for an ellipsoid tip");
    t.kind = TipProfile::Kind::Ellipsoid;
    t.a = w.tip_semi_axis_radial / R0;
    t.c = w.tip_semi_axis_vertical / R0;
  }
  return t;
}

} // namespace

bool Model::symmetric() const {
  const auto& a = cantilever.potential;
  const auto& b = substrate.potential;
  return cantilever.shape == WallShape::Flat && a.kind == b.kind && a.W0 == b.W0 && a.dA == b.dA &&
         a.A == b.A;
}

Model make_model(const Case& c) {
  const ShellSpec& s = c.shell;
  require(s.radius > 0, "[shell] radius must be > 0");
  const double R0 = s.radius;
  const double nu = s.poisson_ratio;
  require(nu > -1.0 && nu <= 0.5, "[shell] poisson_ratio must lie in (-1, 0.5]");

  double chi = 0, kb = 0;
  if (s.youngs_modulus && s.thickness) {
    require(*s.youngs_modulus > 0 && *s.thickness > 0, "[shell] youngs_modulus and thickness must be > 0");
    chi = *s.youngs_modulus * *s.thickness;                                   // chi = E h
    kb = *s.youngs_modulus * std::pow(*s.thickness, 3) / (12.0 * (1.0 - nu * nu)); // eqn (10)
  } else if (s.area_dilatation_modulus && s.bending_modulus) {
    chi = *s.area_dilatation_modulus;
    kb = *s.bending_modulus;
  } else {
    throw std::invalid_argument(
        "[shell] needs youngs_modulus + thickness, or area_dilatation_modulus + bending_modulus");
  }
  require(chi > 0, "[shell] the area-dilatation modulus must be > 0");
  require(kb > 0, "[shell] the bending modulus must be > 0");

  Model m;
  m.scales.length = R0;
  m.scales.tension = chi;

  m.law.kind = s.law;
  m.law.b = s.mooney_rivlin_b;
  m.law.C = s.skalak_c;
  m.law.nu = nu;
  m.bending.kb = kb / (chi * R0 * R0);   // eqn (9)
  m.bending.nu = nu;
  m.gamma = s.surface_tension / chi;

  // [effects]: the physical effects (docs/effects.md); each at its off value leaves the model as it was
  const EffectsSpec& fx = c.effects;
  require(fx.prestretch >= 1.0 && std::isfinite(fx.prestretch), "[effects] prestretch must be >= 1");
  m.law.prestretch = fx.prestretch;
  require(!(fx.yield_stress && fx.yield_moment), "[effects] give yield_stress or yield_moment, not both");
  if (fx.yield_stress) {
    require(s.thickness.has_value(), "[effects] yield_stress needs the polymer form (youngs_modulus + thickness)");
    require(*fx.yield_stress > 0, "[effects] yield_stress must be > 0");
    m.bending.m_p = *fx.yield_stress * *s.thickness * *s.thickness / 4.0 / (chi * R0); // m_p = sigma_y h^2 / 4
  } else if (fx.yield_moment) {
    require(*fx.yield_moment > 0, "[effects] yield_moment must be > 0");
    m.bending.m_p = *fx.yield_moment / (chi * R0);
  }
  require(fx.drainage_compliance >= 0, "[effects] drainage_compliance must be >= 0");
  require(fx.drainage_compliance == 0 || c.fluid.kind == FluidKind::Liquid,
          "[effects] drainage_compliance applies to [fluid] kind = \"liquid\"");
  m.fluid.drainage = fx.drainage_compliance * chi / std::pow(R0, 4);

  m.cantilever.side = WallSide::Upper;
  m.cantilever.shape = c.cantilever.shape;
  m.cantilever.tip = make_tip(c.cantilever, R0);
  if (c.cantilever.shape == WallShape::Sphere) {
    require(c.cantilever.tip_radius > 0, "[cantilever] tip_radius must be > 0 for a spherical tip");
    m.cantilever.Rc = c.cantilever.tip_radius / R0;
  }
  m.cantilever.potential = make_potential(c.cantilever, chi, R0, "cantilever");
  m.substrate.side = WallSide::Lower;
  m.substrate.shape = WallShape::Flat;
  m.substrate.potential = make_potential(c.substrate, chi, R0, "substrate");

  m.fluid.kind = c.fluid.kind;
  m.fluid.g = c.fluid.polytropic_exponent;
  m.fluid.PA = c.fluid.ambient_pressure * R0 / chi;
  m.fluid.P0 = m.fluid.PA + 2.0 * (m.gamma + m.unloaded_tension()); // Laplace: the gas holds the pre-stretch

  m.groups.kb_hat = m.bending.kb;
  m.groups.PA_hat = m.fluid.PA;
  m.groups.gamma_hat = m.gamma;
  m.groups.W0_hat = m.cantilever.potential.W0;
  m.groups.A_hat = m.cantilever.potential.A;
  m.groups.dA_hat = m.cantilever.potential.dA;
  return m;
}

} // namespace afm::model
