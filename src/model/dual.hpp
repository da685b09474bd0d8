#pragma once
// Forward-mode dual numbers: value plus N directional derivatives.
// The laws, potentials and shell equations are templated on the scalar type, so one
// function gives a value (T = double) and its derivatives (T = Dual<N>).
// The parts are of type S (double by default); Dual<N, T> over another scalar type T nests, so
// a function of T differentiated once more stays a function of T: the membrane tensions are
// dW/dlambda taken this way from the energy (membrane_laws.hpp), for T = double and T = Dual<N>.
#include <array>
#include <cmath>
#include <type_traits>

namespace afm {

template <int N, class S = double>
struct Dual {
  S v = S(0.0);
  std::array<S, N> d{};

  constexpr Dual() = default;
  constexpr Dual(double value) : v(value) {} // NOLINT: a constant promotes implicitly
  constexpr Dual(const S& value) requires(!std::is_same_v<S, double>) : v(value) {} // NOLINT: so does a scalar
  /// The k-th independent variable with value `value`.
  static Dual variable(const S& value, int k) {
    Dual x(value);
    x.d[k] = S(1.0);
    return x;
  }

  Dual& operator+=(const Dual& b) { v += b.v; for (int i = 0; i < N; ++i) d[i] += b.d[i]; return *this; }
  Dual& operator-=(const Dual& b) { v -= b.v; for (int i = 0; i < N; ++i) d[i] -= b.d[i]; return *this; }
  Dual& operator*=(const Dual& b) { for (int i = 0; i < N; ++i) d[i] = d[i] * b.v + v * b.d[i]; v *= b.v; return *this; }
  Dual& operator/=(const Dual& b) {
    const S inv = 1.0 / b.v;
    for (int i = 0; i < N; ++i) d[i] = (d[i] - v * inv * b.d[i]) * inv;
    v *= inv;
    return *this;
  }
};

template <int N, class S> Dual<N, S> operator+(Dual<N, S> a, const Dual<N, S>& b) { return a += b; }
template <int N, class S> Dual<N, S> operator-(Dual<N, S> a, const Dual<N, S>& b) { return a -= b; }
template <int N, class S> Dual<N, S> operator*(Dual<N, S> a, const Dual<N, S>& b) { return a *= b; }
template <int N, class S> Dual<N, S> operator/(Dual<N, S> a, const Dual<N, S>& b) { return a /= b; }
template <int N, class S> Dual<N, S> operator+(Dual<N, S> a, double b) { a.v += b; return a; }
template <int N, class S> Dual<N, S> operator+(double b, Dual<N, S> a) { a.v += b; return a; }
template <int N, class S> Dual<N, S> operator-(Dual<N, S> a, double b) { a.v -= b; return a; }
template <int N, class S> Dual<N, S> operator-(double b, const Dual<N, S>& a) { Dual<N, S> r(b); return r -= a; }
template <int N, class S> Dual<N, S> operator*(Dual<N, S> a, double b) { a.v *= b; for (auto& x : a.d) x *= b; return a; }
template <int N, class S> Dual<N, S> operator*(double b, Dual<N, S> a) { return a * b; }
template <int N, class S> Dual<N, S> operator/(Dual<N, S> a, double b) { return a * (1.0 / b); }
template <int N, class S> Dual<N, S> operator/(double b, const Dual<N, S>& a) { Dual<N, S> r(b); return r /= a; }
template <int N, class S> Dual<N, S> operator-(Dual<N, S> a) { return a * -1.0; }

template <int N, class S> bool operator<(const Dual<N, S>& a, const Dual<N, S>& b) { return a.v < b.v; }
template <int N, class S> bool operator>(const Dual<N, S>& a, const Dual<N, S>& b) { return a.v > b.v; }
template <int N, class S> bool operator<(const Dual<N, S>& a, double b) { return a.v < b; }
template <int N, class S> bool operator>(const Dual<N, S>& a, double b) { return a.v > b; }

namespace detail {
template <int N, class S> Dual<N, S> chain(const Dual<N, S>& a, const S& f, const S& df) {
  Dual<N, S> r(f);
  for (int i = 0; i < N; ++i) r.d[i] = df * a.d[i];
  return r;
}
} // namespace detail

template <int N, class S> Dual<N, S> sin(const Dual<N, S>& a) {
  using std::cos;
  using std::sin;
  return detail::chain(a, S(sin(a.v)), S(cos(a.v)));
}
template <int N, class S> Dual<N, S> cos(const Dual<N, S>& a) {
  using std::cos;
  using std::sin;
  return detail::chain(a, S(cos(a.v)), S(-sin(a.v)));
}
template <int N, class S> Dual<N, S> exp(const Dual<N, S>& a) {
  using std::exp;
  const S e = exp(a.v);
  return detail::chain(a, e, e);
}
template <int N, class S> Dual<N, S> log(const Dual<N, S>& a) {
  using std::log;
  return detail::chain(a, S(log(a.v)), S(1.0 / a.v));
}
template <int N, class S> Dual<N, S> sqrt(const Dual<N, S>& a) {
  using std::sqrt;
  const S s = sqrt(a.v);
  return detail::chain(a, s, S(0.5 / s));
}
template <int N, class S> Dual<N, S> pow(const Dual<N, S>& a, double e) {
  using std::pow;
  const S p = pow(a.v, e);
  return detail::chain(a, p, S(e * pow(a.v, e - 1.0)));
}
template <int N, class S> Dual<N, S> abs(const Dual<N, S>& a) { return a.v < 0 ? -a : a; }

/// Value part, for T = double or a Dual (of any depth).
inline double value_of(double x) { return x; }
template <int N, class S> double value_of(const Dual<N, S>& x) { return value_of(x.v); }

} // namespace afm
