/**
 * @file
 * Forward-mode automatic differentiation: a number that carries, beside
 * its value, its partial derivatives with respect to N independent
 * variables, so that a closure written once for a generic number type
 * gives exact derivatives (a manufactured solution's source terms, say).
 *
 * Dual<T, N> is x = value + Σ_i d[i] ε_i with ε_i ε_j = 0: every operation
 * applies the chain rule to d. T may itself be a Dual (nesting), so that
 * Dual<Dual<double, N>, N> carries second derivatives: seed a variable as
 * Outer::variable(Inner::variable(x, i), i), and f.d[i].d[j] is ∂²f/∂x_i∂x_j.
 *
 * The value of every result is computed by the same operation on the
 * values as the one on doubles (a · b, a / b, std::pow(a, c), ...), so
 * that a closure evaluated with a Dual has the value of its double
 * evaluation, bit for bit. Comparisons compare the values only (down to
 * the innermost double), so branches take the double path's side.
 *
 * The functions (operators, sqrt, pow, exp, log, sin, cos, abs, min, max)
 * are friends defined in the class: argument-dependent lookup finds them
 * for a Dual, and they hide nothing that ordinary lookup finds for a
 * double. Code generic in its number type writes `using std::sqrt;` and
 * then `sqrt(x)`.
 */
#ifndef gyre_physics_dual_number_h
#define gyre_physics_dual_number_h

#include <array>
#include <cmath>
#include <type_traits>

namespace gyre
{
  template <typename T, int N>
  struct Dual
  {
    T                value; ///< the value
    std::array<T, N> d;     ///< d[i] = ∂value/∂x_i

    /// Zero, with zero derivatives.
    Dual()
      : value()
      , d()
    {}

    /// A constant: the derivatives are zero.
    Dual(const T &v)
      : value(v)
      , d()
    {}

    /// A constant from a double where T is itself a Dual.
    template <typename U = T, typename = std::enable_if_t<!std::is_same_v<U, double>>>
    Dual(const double v)
      : value(v)
      , d()
    {}

    /// The independent variable number i at `v`: d[i] = 1, the others 0.
    static Dual
    variable(const T &v, const unsigned int i)
    {
      Dual x(v);
      x.d[i] = T(1.);
      return x;
    }

    // Sums and differences: (a ± b)' = a' ± b'.
    friend Dual
    operator+(const Dual &a, const Dual &b)
    {
      Dual r(a.value + b.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = a.d[i] + b.d[i];
      return r;
    }
    friend Dual
    operator+(const Dual &a, const double c)
    {
      Dual r(a.value + c);
      r.d = a.d;
      return r;
    }
    friend Dual
    operator+(const double c, const Dual &a)
    {
      Dual r(c + a.value);
      r.d = a.d;
      return r;
    }
    friend Dual
    operator-(const Dual &a, const Dual &b)
    {
      Dual r(a.value - b.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = a.d[i] - b.d[i];
      return r;
    }
    friend Dual
    operator-(const Dual &a, const double c)
    {
      Dual r(a.value - c);
      r.d = a.d;
      return r;
    }
    friend Dual
    operator-(const double c, const Dual &a)
    {
      Dual r(c - a.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = -a.d[i];
      return r;
    }
    friend Dual
    operator-(const Dual &a)
    {
      Dual r(-a.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = -a.d[i];
      return r;
    }

    // Products: (a b)' = a' b + a b'; (c a)' = c a'.
    friend Dual
    operator*(const Dual &a, const Dual &b)
    {
      Dual r(a.value * b.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = a.d[i] * b.value + a.value * b.d[i];
      return r;
    }
    friend Dual
    operator*(const Dual &a, const double c)
    {
      Dual r(a.value * c);
      for (int i = 0; i < N; ++i)
        r.d[i] = a.d[i] * c;
      return r;
    }
    friend Dual
    operator*(const double c, const Dual &a)
    {
      Dual r(c * a.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = c * a.d[i];
      return r;
    }

    // Quotients: (a/b)' = (a' − (a/b) b')/b; (c/a)' = −(c/a) a'/a.
    friend Dual
    operator/(const Dual &a, const Dual &b)
    {
      Dual r(a.value / b.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = (a.d[i] - r.value * b.d[i]) / b.value;
      return r;
    }
    friend Dual
    operator/(const Dual &a, const double c)
    {
      Dual r(a.value / c);
      for (int i = 0; i < N; ++i)
        r.d[i] = a.d[i] / c;
      return r;
    }
    friend Dual
    operator/(const double c, const Dual &a)
    {
      Dual r(c / a.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = -r.value * a.d[i] / a.value;
      return r;
    }

    Dual &
    operator+=(const Dual &b)
    {
      return *this = *this + b;
    }
    Dual &
    operator+=(const double c)
    {
      return *this = *this + c;
    }
    Dual &
    operator-=(const Dual &b)
    {
      return *this = *this - b;
    }
    Dual &
    operator-=(const double c)
    {
      return *this = *this - c;
    }
    Dual &
    operator*=(const Dual &b)
    {
      return *this = *this * b;
    }
    Dual &
    operator*=(const double c)
    {
      return *this = *this * c;
    }
    Dual &
    operator/=(const Dual &b)
    {
      return *this = *this / b;
    }
    Dual &
    operator/=(const double c)
    {
      return *this = *this / c;
    }

    // Comparisons: of the values.
#define GYRE_DUAL_COMPARISON(op)                                                                   \
  friend bool operator op(const Dual &a, const Dual &b) { return a.value op b.value; }            \
  friend bool operator op(const Dual &a, const double c) { return a.value op c; }                 \
  friend bool operator op(const double c, const Dual &a) { return c op a.value; }
    GYRE_DUAL_COMPARISON(<)
    GYRE_DUAL_COMPARISON(>)
    GYRE_DUAL_COMPARISON(<=)
    GYRE_DUAL_COMPARISON(>=)
    GYRE_DUAL_COMPARISON(==)
    GYRE_DUAL_COMPARISON(!=)
#undef GYRE_DUAL_COMPARISON

    /// (√a)' = a'/(2 √a).
    friend Dual
    sqrt(const Dual &a)
    {
      using std::sqrt;
      Dual r(sqrt(a.value));
      for (int i = 0; i < N; ++i)
        r.d[i] = a.d[i] / (2. * r.value);
      return r;
    }

    /// (a^c)' = c a^(c−1) a' for a constant exponent c.
    friend Dual
    pow(const Dual &a, const double c)
    {
      using std::pow;
      Dual    r(pow(a.value, c));
      const T slope = c * pow(a.value, c - 1.);
      for (int i = 0; i < N; ++i)
        r.d[i] = slope * a.d[i];
      return r;
    }

    /// (a^b)' = a^b (b' ln a + b a'/a).
    friend Dual
    pow(const Dual &a, const Dual &b)
    {
      using std::log;
      using std::pow;
      Dual    r(pow(a.value, b.value));
      const T log_a = log(a.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = r.value * (b.d[i] * log_a + b.value * a.d[i] / a.value);
      return r;
    }

    /// (e^a)' = e^a a'.
    friend Dual
    exp(const Dual &a)
    {
      using std::exp;
      Dual r(exp(a.value));
      for (int i = 0; i < N; ++i)
        r.d[i] = r.value * a.d[i];
      return r;
    }

    /// (ln a)' = a'/a.
    friend Dual
    log(const Dual &a)
    {
      using std::log;
      Dual r(log(a.value));
      for (int i = 0; i < N; ++i)
        r.d[i] = a.d[i] / a.value;
      return r;
    }

    /// (sin a)' = cos a · a'.
    friend Dual
    sin(const Dual &a)
    {
      using std::cos;
      using std::sin;
      Dual    r(sin(a.value));
      const T slope = cos(a.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = slope * a.d[i];
      return r;
    }

    /// (cos a)' = −sin a · a'.
    friend Dual
    cos(const Dual &a)
    {
      using std::cos;
      using std::sin;
      Dual    r(cos(a.value));
      const T slope = -sin(a.value);
      for (int i = 0; i < N; ++i)
        r.d[i] = slope * a.d[i];
      return r;
    }

    /// |a|' = sign(a) a' (the derivative from the right at 0).
    friend Dual
    abs(const Dual &a)
    {
      return a.value < 0. ? -a : a;
    }

    /// The smaller operand, value and derivatives; the first on a tie (as
    /// std::min).
    friend Dual
    min(const Dual &a, const Dual &b)
    {
      return b < a ? b : a;
    }
    friend Dual
    min(const Dual &a, const double c)
    {
      return c < a ? Dual(c) : a;
    }
    friend Dual
    min(const double c, const Dual &a)
    {
      return a < c ? a : Dual(c);
    }

    /// The larger operand, value and derivatives; the first on a tie (as
    /// std::max).
    friend Dual
    max(const Dual &a, const Dual &b)
    {
      return a < b ? b : a;
    }
    friend Dual
    max(const Dual &a, const double c)
    {
      return a < c ? Dual(c) : a;
    }
    friend Dual
    max(const double c, const Dual &a)
    {
      return c < a ? a : Dual(c);
    }
  };

  /// The innermost double of a number: itself for a double.
  inline double
  value_of(const double x)
  {
    return x;
  }

  /// The innermost double of a (nested) Dual.
  template <typename T, int N>
  double
  value_of(const Dual<T, N> &x)
  {
    return value_of(x.value);
  }

  /// The closures' number for derivatives with respect to the three space
  /// coordinates and the time.
  using ADNumber = Dual<double, 4>;
} // namespace gyre

#endif
