#pragma once
// Rigid walls and the local film thickness delta (Appendix A of the paper).
// Coordinates (r, z) = (sigma, z), z up from the substrate plane z = 0.
//   substrate, flat:               delta = z                                 
//   cantilever, flat at z = zw:    delta = zw - z                            
//   cantilever, sphere of radius Rc centred at (0, zw): the closest point follows (A-5a,b),
//                                  delta = sqrt(r^2 + (zw - z)^2) - Rc       
//   cantilever, general tip z_c = f(sigma_c) with its apex at (0, zw): Newton on the
//                                  minimum-distance condition (A-3)-(A-9), tip_profile.hpp
// Each wall carries its own potential, so cantilever and substrate can wet differently.
#include "model/potentials.hpp"
#include "model/tip_profile.hpp"

namespace afm::model {

enum class WallSide { Lower, Upper };

struct Wall {
  WallSide side = WallSide::Lower;
  WallShape shape = WallShape::Flat;
  double Rc = 0.0;  ///< tip radius / R0 (sphere)
  TipProfile tip;   ///< paraboloid or ellipsoid
  Potential potential;

  /// Height of the position parameter zw above the wall's lowest point: Rc for the sphere
  /// (zw is its centre, as in A-5), 0 for the flat wall and the general tips (zw is the apex).
  double apex_offset() const { return shape == WallShape::Sphere ? Rc : 0.0; }

  /// Gap delta from the shell point (r, z) to the wall at position zw (see apex_offset), with
  /// its gradient (d_r, d_z), the unit normal out of the wall at the closest point. Returns
  /// false, with finite outputs, when a general tip's projection fails
  /// (TipProfile::project gives the reason); callers turn that into a recoverable failure.
  template <class T>
  bool gap(const T& r, const T& z, const T& zw, T& delta, T& d_r, T& d_z) const {
    if (side == WallSide::Lower) {
      delta = z - zw; d_r = T(0.0); d_z = T(1.0);
      return true;
    }
    switch (shape) {
      case WallShape::Flat:
        delta = zw - z; d_r = T(0.0); d_z = T(-1.0);
        return true;
      case WallShape::Sphere: {
        using std::sqrt;
        const T dz = z - zw;
        const T dist = sqrt(r * r + dz * dz);
        delta = dist - Rc;
        d_r = r / dist;
        d_z = dz / dist;
        return true;
      }
      case WallShape::Paraboloid:
      case WallShape::Ellipsoid: break;
    }
    return tip.distance(r, z, zw, delta, d_r, d_z);
  }

  /// Interaction energy density w and its gradient (w_r, w_z) at the shell point (r, z);
  /// false when gap() fails.
  template <class T>
  bool interaction(const T& r, const T& z, const T& zw, T& w, T& w_r, T& w_z) const {
    T delta, d_r, d_z;
    const bool ok = gap(r, z, zw, delta, d_r, d_z);
    w = potential.energy(delta);
    const T s = potential.slope(delta);
    w_r = s * d_r;
    w_z = s * d_z;
    return ok;
  }
};

} // namespace afm::model
