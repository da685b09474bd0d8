#include "observe/observables.hpp"

#include <algorithm>
#include <cmath>

namespace afm::observe {
namespace {

/// A shell point as a wall sees it (for the substrate in the mirrored problem: the mirror image
/// of a sampled point of the upper half).
struct Facing { double r, z, n_r, n_z; };

/// The smallest gap to one wall and where, and the radial extent of its repulsive contact zone.
struct WallContact {
  double min_gap = 0, min_gap_r = 0, contact_radius = 0;
  bool ring = false; ///< the contact is a ring around a dimple (the pole lifted off)
};

/// Scans the interior samples facing wall w; the pole (r = 0) enters through pole_gap. Contact:
/// inside deltaA for the attractive-repulsive potential, else where Pi exceeds 1e-3 of its
/// largest value on the samples.
WallContact wall_contact(const model::Wall& w, double zw, double pole_gap, const std::vector<Facing>& pts) {
  const auto& pot = w.potential;
  WallContact c;
  c.min_gap = pole_gap;
  std::vector<double> gaps(pts.size()), pis(pts.size());
  double max_pi = 0.0;
  for (size_t i = 0; i < pts.size(); ++i) {
    double d, dr, dz;
    w.gap(pts[i].r, pts[i].z, zw, d, dr, dz);
    if (d < c.min_gap) { c.min_gap = d; c.min_gap_r = pts[i].r; }
    gaps[i] = d;
    pis[i] = pot.slope(d) * (dr * pts[i].n_r + dz * pts[i].n_z);
    max_pi = std::max(max_pi, pis[i]);
  }
  const bool ar = pot.kind == model::PotentialKind::AttractiveRepulsive;
  for (size_t i = 0; i < pts.size(); ++i) {
    const bool in_contact = ar ? gaps[i] < pot.dA : pis[i] > 1e-3 * max_pi;
    if (in_contact) c.contact_radius = std::max(c.contact_radius, pts[i].r);
  }
  const double range = ar ? pot.dA : c.min_gap;
  c.ring = c.min_gap_r > 0.0 && (pole_gap - c.min_gap) > range;
  return c;
}

double wall_gap(const model::Wall& w, double r, double z, double zw) {
  double d, dr, dz;
  w.gap(r, z, zw, d, dr, dz);
  return d;
}

} // namespace

bool densities(const model::Model& m, const MeridianPoint& p, double z_cs, Densities& q) {
  double wc, wc_r, wc_z, ws, ws_r, ws_z;
  if (!m.cantilever.interaction(p.r, p.z, z_cs, wc, wc_r, wc_z)) return false;
  if (!m.substrate.interaction(p.r, p.z, 0.0, ws, ws_r, ws_z)) return false;
  const double two_H = p.kappa_s + p.kappa_phi; // outward normal
  const double dA = p.r * p.lam_s;               // deformed area per ds0 and radian
  const double sn = std::sin(p.s0);
  q[D_STRETCH] = sn * m.law.energy(p.lam_s, p.lam_phi);
  q[D_BEND] = sn * m.bending.energy(p.K_s, p.K_phi);
  q[D_INT_C] = dA * wc;
  q[D_INT_S] = dA * ws;
  q[D_AREA] = dA;
  // eqn (6): dw/dn = w_r n_r + w_z n_z
  q[D_TRAC_C] = dA * ((wc_r * p.n_r + wc_z * p.n_z) + two_H * wc) * p.n_z;
  q[D_TRAC_S] = dA * ((ws_r * p.n_r + ws_z * p.n_z) + two_H * ws) * p.n_z;
  q[D_PULL_S] = dA * ws_z;
  return true;
}

double disjoining_pressure(const model::Wall& w, double zw, double r, double z, double n_r, double n_z) {
  double d, dr, dz;
  w.gap(r, z, zw, d, dr, dz);
  return w.potential.slope(d) * (dr * n_r + dz * n_z);
}

path::Observables observables(const Meridian& mr, const model::Model& m) {
  path::Observables o;
  Densities q{};
  for (size_t k = 0; k < mr.weight.size(); ++k)
    for (int i = 0; i < N_DENSITIES; ++i) q[static_cast<size_t>(i)] += mr.weight[k] * mr.density[k][static_cast<size_t>(i)];
  // per radian -> whole shell: 2 pi, and twice that for the mirrored half shell
  const double two_pi = 2.0 * M_PI, whole = mr.mirrored ? 2.0 * two_pi : two_pi;
  const double p = mr.overpressure, zcs = mr.z_cs;
  const MeridianPoint& north = mr.points.front();
  const MeridianPoint& last = mr.points.back(); // the south pole, or the equator when mirrored
  o.z_cs = zcs;
  o.z_pole = north.z;
  o.pole_gap = wall_gap(m.cantilever, 0.0, o.z_pole, zcs);
  o.W_stretch = whole * q[D_STRETCH];
  o.W_bend = whole * q[D_BEND];
  o.W_int = whole * (q[D_INT_C] + q[D_INT_S]);
  o.W_surface = m.gamma * whole * q[D_AREA];
  o.volume = mr.volume;
  o.W_gas = m.fluid.compression_energy(o.volume);
  o.overpressure = p;
  if (!mr.mirrored) {
    // eqn (6) over the whole surface for each wall: the push on the cantilever, and (second
    // way) the push transmitted to the substrate, equal in equilibrium.
    o.force = two_pi * q[D_TRAC_C];
    o.force_equator = -two_pi * q[D_TRAC_S];
  } else {
    // eqn (6) over the closed surface: the lower half is the mirror image, on which the
    // cantilever's traction equals minus the substrate's traction on the upper half.
    o.force = two_pi * (q[D_TRAC_C] - q[D_TRAC_S]);
    // Vertical balance of the upper half: cut force + pressure on the projected equator disc
    // = cantilever push + substrate pull on that half; the latter is subtracted twice to give
    // the cantilever's push on the whole shell.
    const double re = last.r;
    o.force_equator = two_pi * mr.equator_n_z + M_PI * re * re * p - 2.0 * two_pi * q[D_PULL_S];
  }
  o.pole_curvature = north.kappa_s;
  o.south_pole_curvature = mr.mirrored ? o.pole_curvature : last.kappa_s;
  o.south_pole_height = mr.mirrored ? zcs - o.z_pole : last.z;

  // Contact measures on the interior samples: the points themselves for the cantilever, and
  // for the substrate either the same or (mirrored) their images in the lower half.
  const size_t interior_end = mr.mirrored ? mr.points.size() : mr.points.size() - 1;
  std::vector<Facing> upper, lower;
  for (size_t i = 1; i < interior_end; ++i) {
    const MeridianPoint& pt = mr.points[i];
    upper.push_back({pt.r, pt.z, pt.n_r, pt.n_z});
    lower.push_back(mr.mirrored ? Facing{pt.r, zcs - pt.z, pt.n_r, -pt.n_z} : upper.back());
  }
  const WallContact c = wall_contact(m.cantilever, zcs, o.pole_gap, upper);
  o.min_gap = c.min_gap;
  o.min_gap_r = c.min_gap_r;
  o.contact_radius = c.contact_radius;
  o.ring_contact = c.ring;
  const WallContact s = wall_contact(m.substrate, 0.0, wall_gap(m.substrate, 0.0, o.south_pole_height, 0.0), lower);
  o.substrate_min_gap = s.min_gap;
  o.substrate_min_gap_r = s.min_gap_r;
  return o;
}

path::Profile profile(const Meridian& mr, const model::Model& m) {
  path::Profile pr;
  const double zcs = mr.z_cs;
  for (const MeridianPoint& p : mr.points) {
    pr.s0.push_back(p.s0);
    pr.r.push_back(p.r);
    pr.z.push_back(p.z);
    pr.tau_s.push_back(p.tau_s);
    pr.tau_phi.push_back(p.tau_phi);
    pr.Pi_cantilever.push_back(disjoining_pressure(m.cantilever, zcs, p.r, p.z, p.n_r, p.n_z));
    pr.Pi_substrate.push_back(disjoining_pressure(m.substrate, 0.0, p.r, p.z, p.n_r, p.n_z));
  }
  if (!mr.mirrored) return pr;
  // The lower half: s0 -> pi - s0, z -> z_cs - z, the walls exchanged (the equator once).
  const path::Profile upper = pr;
  for (size_t i = upper.s0.size() - 1; i-- > 0;) {
    pr.s0.push_back(M_PI - upper.s0[i]);
    pr.r.push_back(upper.r[i]);
    pr.z.push_back(zcs - upper.z[i]);
    pr.tau_s.push_back(upper.tau_s[i]);
    pr.tau_phi.push_back(upper.tau_phi[i]);
    pr.Pi_cantilever.push_back(upper.Pi_substrate[i]);
    pr.Pi_substrate.push_back(upper.Pi_cantilever[i]);
  }
  return pr;
}

} // namespace afm::observe
