#include "path/wall_homotopy.hpp"

#include <stdexcept>

namespace afm::path {

bool needs_wall_homotopy(const model::Model& m) {
  return !m.symmetric() && m.cantilever.potential.kind == model::PotentialKind::AttractiveRepulsive &&
         m.substrate.potential.kind == model::PotentialKind::AttractiveRepulsive;
}

model::Model blend_cantilever(const model::Model& m, double t) {
  if (!(t >= 0.0 && t <= 1.0)) throw std::invalid_argument("blend_cantilever: t outside [0, 1]");
  if (m.cantilever.potential.kind != model::PotentialKind::AttractiveRepulsive ||
      m.substrate.potential.kind != model::PotentialKind::AttractiveRepulsive)
    throw std::invalid_argument("blend_cantilever: both walls need the attractive-repulsive potential (eqn 1)");
  model::Model b = m;
  if (t == 1.0) return b;
  model::Potential& p = b.cantilever.potential;
  const model::Potential& pc = m.cantilever.potential;
  const model::Potential& ps = m.substrate.potential;
  p.W0 = (1.0 - t) * ps.W0 + t * pc.W0;
  p.dA = (1.0 - t) * ps.dA + t * pc.dA;
  p.delta_reg = pc.dA > 0.0 ? pc.delta_reg * p.dA / pc.dA : ps.delta_reg;
  if (t == 0.0 || m.cantilever.shape == model::WallShape::Flat) {
    b.cantilever.shape = model::WallShape::Flat;
    return b;
  }
  // curvature scaled by t: every length of the tip divided by t
  b.cantilever.Rc = m.cantilever.Rc / t;
  b.cantilever.tip.Rc = m.cantilever.tip.Rc / t;
  b.cantilever.tip.a = m.cantilever.tip.a / t;
  b.cantilever.tip.c = m.cantilever.tip.c / t;
  return b;
}

} // namespace afm::path
