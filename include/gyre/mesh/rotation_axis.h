/**
 * @file
 * The axis a case turns about: any line in 3D, any point in 2D.
 */
#ifndef gyre_mesh_rotation_axis_h
#define gyre_mesh_rotation_axis_h

#include <deal.II/base/exceptions.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <cmath>

namespace gyre
{
  using namespace dealii;

  /**
   * The axis of rotation: the line through `origin` along the unit vector
   * `direction` (in 2D the normal of the plane through a point). Every
   * cylindrical quantity of a case — the radius, the azimuthal velocity, the
   * rotor's rigid rotation, ω×x, the centrifugal acceleration, the torque —
   * is taken about it.
   *
   * Each operation maps to the axis frame (x', y', z') whose z' is the axis
   * and whose origin is on it, does the work there and maps back. For the z
   * axis through the origin, the default, the maps are the identity and
   * every result is bit for bit what the formulas in x, y, z give.
   */
  template <int dim>
  class RotationAxis
  {
  public:
    /// The z axis through the origin.
    RotationAxis() = default;

    /// The line through `origin` along `direction` (normalised here; in 2D
    /// it must be the z direction).
    RotationAxis(const std::array<double, 3> &origin, const std::array<double, 3> &direction)
    {
      for (unsigned int d = 0; d < dim; ++d)
        o[d] = origin[d];
      const double n = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] +
                                 direction[2] * direction[2]);
      AssertThrow(n > 0, ExcMessage("the axis direction is the zero vector"));
      const std::array<double, 3> a = {{direction[0] / n, direction[1] / n, direction[2] / n}};
      AssertThrow(dim == 3 || (a[0] == 0 && a[1] == 0),
                  ExcMessage("a 2D case turns about the z direction: 'Axis direction' "
                             "must be 0, 0, 1"));
      standard_direction = a[0] == 0 && a[1] == 0 && a[2] > 0;
      shifted            = o.norm() != 0;
      if (dim == 3 && !standard_direction)
        {
          // e1 ⟂ a from the coordinate axis least aligned with a; e2 = a × e1.
          const double       x = std::abs(a[0]), y = std::abs(a[1]), z = std::abs(a[2]);
          const unsigned int k = x <= y && x <= z ? 0 : (y <= z ? 1 : 2);
          std::array<double, 3> e1{};
          e1[k]           = 1;
          const double ak = a[k];
          for (unsigned int d = 0; d < 3; ++d)
            e1[d] -= ak * a[d];
          const double m = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
          for (unsigned int d = 0; d < 3; ++d)
            e1[d] /= m;
          const std::array<double, 3> e2 = {{a[1] * e1[2] - a[2] * e1[1],
                                             a[2] * e1[0] - a[0] * e1[2],
                                             a[0] * e1[1] - a[1] * e1[0]}};
          for (unsigned int d = 0; d < 3; ++d)
            {
              basis[0][d] = e1[d];
              basis[1][d] = e2[d];
              basis[2][d] = a[d];
            }
        }
    }

    /// True for the z axis through the origin.
    bool
    is_standard() const
    {
      return standard_direction && !shifted;
    }

    /// True when the axis is along z (always in 2D), wherever it passes.
    bool
    along_z() const
    {
      return standard_direction;
    }

    /// The unit vector along the axis (zero in 2D, whose axis is normal to
    /// the plane).
    Tensor<1, dim>
    direction() const
    {
      Tensor<1, dim> a;
      if (dim == 3)
        for (unsigned int d = 0; d < dim; ++d)
          a[d] = basis[2][d];
      return a;
    }

    const Point<dim> &
    origin() const
    {
      return o;
    }

    /// A vector's components in the axis frame (x', y', z').
    Tensor<1, dim>
    vector_to_axis(const Tensor<1, dim> &v) const
    {
      return change_basis(v, false);
    }

    /// A vector from its components in the axis frame.
    Tensor<1, dim>
    vector_from_axis(const Tensor<1, dim> &w) const
    {
      return change_basis(w, true);
    }

    /// A point's coordinates in the axis frame.
    Point<dim>
    to_axis(const Point<dim> &x) const
    {
      return Point<dim>(vector_to_axis(shifted ? Tensor<1, dim>(x - o) : Tensor<1, dim>(x)));
    }

    /// A point from its coordinates in the axis frame.
    Point<dim>
    from_axis(const Point<dim> &y) const
    {
      const Tensor<1, dim> v = vector_from_axis(Tensor<1, dim>(y));
      return shifted ? Point<dim>(o + v) : Point<dim>(v);
    }

    /// Distance from the axis.
    double
    radius(const Point<dim> &x) const
    {
      const Point<dim> y = to_axis(x);
      return std::hypot(y[0], y[1]);
    }

    /// Coordinate along the axis.
    double
    axial(const Point<dim> &x) const
    {
      return to_axis(x)[dim - 1];
    }

    /// A vector turned by θ about the axis direction (right-handed).
    Tensor<1, dim>
    rotate_vector(const Tensor<1, dim> &v, const double theta) const
    {
      return vector_from_axis(rotate_about_z(vector_to_axis(v), theta));
    }

    /// A point turned by θ about the axis.
    Point<dim>
    rotate_point(const Point<dim> &x, const double theta) const
    {
      return from_axis(Point<dim>(rotate_about_z(Tensor<1, dim>(to_axis(x)), theta)));
    }

    /// ω e × v, e the axis direction.
    Tensor<1, dim>
    omega_cross(const double omega, const Tensor<1, dim> &v) const
    {
      const Tensor<1, dim> w = vector_to_axis(v);
      Tensor<1, dim>       u;
      u[0] = -omega * w[1];
      u[1] = omega * w[0];
      return vector_from_axis(u);
    }

    /// The velocity of rigid rotation at ω about the axis, ω e × (x − o).
    Tensor<1, dim>
    rigid_velocity(const double omega, const Point<dim> &x) const
    {
      return omega_cross(omega, shifted ? Tensor<1, dim>(x - o) : Tensor<1, dim>(x));
    }

    /// −ω e × (ω e × (x − o)) = ω² (x − o)⊥, the centrifugal acceleration.
    Tensor<1, dim>
    centrifugal(const double omega, const Point<dim> &x) const
    {
      const Point<dim> y = to_axis(x);
      Tensor<1, dim>   g;
      g[0] = omega * omega * y[0];
      g[1] = omega * omega * y[1];
      return vector_from_axis(g);
    }

    /// The azimuthal component u·e_θ of u at x (0 on the axis).
    double
    azimuthal(const Point<dim> &x, const Tensor<1, dim> &u) const
    {
      const Point<dim>     y = to_axis(x);
      const Tensor<1, dim> w = vector_to_axis(u);
      return (-y[1] * w[0] + y[0] * w[1]) / std::max(std::hypot(y[0], y[1]), 1e-300);
    }

    /// The radial component u·e_r of u at x (0 on the axis).
    double
    radial(const Point<dim> &x, const Tensor<1, dim> &u) const
    {
      const Point<dim>     y = to_axis(x);
      const Tensor<1, dim> w = vector_to_axis(u);
      return (y[0] * w[0] + y[1] * w[1]) / std::max(std::hypot(y[0], y[1]), 1e-300);
    }

    /// The moment about the axis of a force F applied at x, e·((x − o) × F).
    double
    moment(const Point<dim> &x, const Tensor<1, dim> &F) const
    {
      const Point<dim>     y = to_axis(x);
      const Tensor<1, dim> f = vector_to_axis(F);
      return y[0] * f[1] - y[1] * f[0];
    }

    /// v turned by θ about the z' axis of the axis frame.
    static Tensor<1, dim>
    rotate_about_z(const Tensor<1, dim> &x, const double theta)
    {
      const double   c = std::cos(theta), s = std::sin(theta);
      Tensor<1, dim> y = x;
      y[0]             = c * x[0] - s * x[1];
      y[1]             = s * x[0] + c * x[1];
      return y;
    }

  private:
    /// B v, the rows of B being e1, e2 and e (to the axis frame), or Bᵀ v
    /// (`back` from it).
    Tensor<1, dim>
    change_basis(const Tensor<1, dim> &v, const bool back) const
    {
      if (standard_direction)
        return v;
      Tensor<1, dim> w;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int d = 0; d < dim; ++d)
          if (back)
            w[d] += basis[i][d] * v[i];
          else
            w[i] += basis[i][d] * v[d];
      return w;
    }

    Point<dim> o;
    /// Rows: e1, e2, e (the axis) in 3D; unused when the axis is along z.
    std::array<std::array<double, 3>, 3> basis{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
    bool standard_direction = true;
    bool shifted            = false;
  };
} // namespace gyre

#endif
