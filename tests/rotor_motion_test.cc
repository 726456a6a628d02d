#include <gtest/gtest.h>

#include <gyre/mesh/rotation_axis.h>
#include <gyre/mesh/rotor_motion.h>

#include <cctype>
#include <cmath>
#include <random>

using namespace gyre;

TEST(RotorMotion, constant_speed_has_no_drift_after_1e5_steps)
{
  RotorMotion                            motion("1.21");
  std::mt19937                           gen(1);
  std::uniform_real_distribution<double> dt(1e-4, 2e-2);
  double                                 t = 0;
  const Tensor<1, 2>                     x({0.1, 0.});
  for (unsigned int i = 0; i < 100000; ++i)
    {
      t += dt(gen);
      motion.advance_to(t);
    }
  EXPECT_DOUBLE_EQ(motion.angle(), 1.21 * t);
  const Tensor<1, 2> y = RotationAxis<2>().rotate_vector(x, motion.angle());
  EXPECT_NEAR(y.norm(), 0.1, 1e-16);
  EXPECT_NEAR(std::atan2(y[1], y[0]), std::remainder(1.21 * t, 2 * M_PI), 1e-12);
}

TEST(RotorMotion, time_dependent_speed_integrates_exactly)
{
  // θ(t) = t + 0.5 (1 − cos t) for ω = 1 + 0.5 sin t.
  RotorMotion motion("1 + 0.5*sin(t)");
  EXPECT_FALSE(motion.is_constant());
  double t = 0;
  for (unsigned int i = 0; i < 100000; ++i)
    {
      t += 1e-3 * (1 + (i % 7));
      motion.advance_to(t);
    }
  EXPECT_NEAR(motion.angle(), t + 0.5 * (1 - std::cos(t)), 1e-9 * t);
}

TEST(RotorMotion, bad_expression_is_a_clear_error)
{
  try
    {
      RotorMotion motion("1 + sin(");
      FAIL() << "no exception";
    }
  catch (const std::exception &e)
    {
      std::string text;
      for (const char c : std::string(e.what()))
        if (!std::isspace(static_cast<unsigned char>(c)))
          text += c;
      EXPECT_NE(text.find("neitheranumbernoranexpression"), std::string::npos);
    }
}

namespace
{
  // A tilted, shifted axis and a point off it.
  const std::array<double, 3> tilted_origin{{0.3, -0.2, 0.5}};
  const std::array<double, 3> tilted_direction{{1., 2., 2.}}; // |.| = 3
  const Point<3>              off_axis(0.7, 0.1, -0.4);
} // namespace

TEST(RotationAxis, z_through_the_origin_is_the_plain_formulas_bit_for_bit)
{
  const RotationAxis<3> axis;
  EXPECT_TRUE(axis.is_standard());
  const Point<3>     x(0.31, -0.17, 0.05);
  const Tensor<1, 3> u({0.2, 0.7, -0.3});
  const double       c = std::cos(0.4), s = std::sin(0.4);
  const Point<3>     y = axis.rotate_point(x, 0.4);
  EXPECT_EQ(y[0], c * x[0] - s * x[1]);
  EXPECT_EQ(y[1], s * x[0] + c * x[1]);
  EXPECT_EQ(y[2], x[2]);
  EXPECT_EQ(axis.radius(x), std::hypot(x[0], x[1]));
  EXPECT_EQ(axis.azimuthal(x, u), (-x[1] * u[0] + x[0] * u[1]) / std::hypot(x[0], x[1]));
  EXPECT_EQ(axis.rigid_velocity(2., x)[0], -2. * x[1]);
  EXPECT_EQ(axis.rigid_velocity(2., x)[1], 2. * x[0]);
  EXPECT_EQ(axis.moment(x, u), x[0] * u[1] - x[1] * u[0]);
}

TEST(RotationAxis, a_tilted_shifted_axis_turns_points_about_itself)
{
  const RotationAxis<3> axis(tilted_origin, tilted_direction);
  EXPECT_FALSE(axis.is_standard());
  const Tensor<1, 3> e = axis.direction();
  EXPECT_NEAR(e[0], 1. / 3, 1e-16);
  EXPECT_NEAR(e[1], 2. / 3, 1e-16);
  EXPECT_NEAR(e[2], 2. / 3, 1e-16);
  // The axis frame is orthonormal and right-handed: the frame's unit
  // vectors map to orthonormal vectors with e1 × e2 = e.
  Tensor<1, 3> e1, e2, z;
  e1[0] = e2[1] = z[2] = 1;
  const Tensor<1, 3> a = axis.vector_from_axis(e1), b = axis.vector_from_axis(e2);
  EXPECT_NEAR(a * b, 0., 1e-15);
  EXPECT_NEAR(a.norm(), 1., 1e-15);
  EXPECT_NEAR(b.norm(), 1., 1e-15);
  EXPECT_NEAR((cross_product_3d(a, b) - e).norm(), 0., 1e-15);
  EXPECT_NEAR((axis.vector_from_axis(z) - e).norm(), 0., 1e-15);
  // The origin is on the axis; so is every point o + s e.
  EXPECT_NEAR(axis.radius(Point<3>(axis.origin() + 0.7 * e)), 0., 1e-15);
  // The radius by hand: |r − (r·e) e|, r = x − o.
  const Tensor<1, 3> r     = off_axis - axis.origin();
  const Tensor<1, 3> r_per = r - (r * e) * e;
  EXPECT_NEAR(axis.radius(off_axis), r_per.norm(), 1e-15);
  EXPECT_NEAR(axis.axial(off_axis), r * e, 1e-15);
  // A turn keeps the radius and the axial coordinate and moves the point
  // by the chord 2 r sin(θ/2); a quarter turn takes r_per to e × r_per.
  const Point<3> y = axis.rotate_point(off_axis, 0.5 * M_PI);
  EXPECT_NEAR(axis.radius(y), r_per.norm(), 1e-15);
  EXPECT_NEAR(axis.axial(y), r * e, 1e-15);
  EXPECT_NEAR((y - (axis.origin() + (r * e) * e + cross_product_3d(e, r_per))).norm(), 0., 1e-15);
  EXPECT_NEAR(off_axis.distance(axis.rotate_point(off_axis, 1.1)),
              2 * r_per.norm() * std::sin(0.55), 1e-15);
  // Turning back and turning full circle give the point back.
  EXPECT_NEAR(off_axis.distance(axis.rotate_point(axis.rotate_point(off_axis, 0.8), -0.8)), 0.,
              1e-15);
  EXPECT_NEAR(off_axis.distance(axis.rotate_point(off_axis, 2 * M_PI)), 0., 1e-15);
}

TEST(RotationAxis, kinematics_about_a_tilted_axis_agree_with_their_definitions)
{
  const RotationAxis<3> axis(tilted_origin, tilted_direction);
  const Tensor<1, 3>    e = axis.direction();
  const Tensor<1, 3>    r = off_axis - axis.origin();
  const double          omega = 1.7;
  // ω e × (x − o), and the derivative of the turn at θ = 0.
  const Tensor<1, 3> w = axis.rigid_velocity(omega, off_axis);
  EXPECT_NEAR((w - omega * cross_product_3d(e, r)).norm(), 0., 1e-15);
  const double   h = 1e-6;
  const Tensor<1, 3> dx =
    (axis.rotate_point(off_axis, omega * h) - axis.rotate_point(off_axis, -omega * h)) / (2 * h);
  EXPECT_NEAR((dx - w).norm(), 0., 1e-9);
  // Vectors turn as points do about an axis through the origin.
  const Tensor<1, 3> v({0.2, -0.5, 0.9});
  EXPECT_NEAR((axis.rotate_vector(v, 0.6) -
               (axis.rotate_point(Point<3>(axis.origin() + v), 0.6) - axis.origin()))
                .norm(),
              0., 1e-15);
  EXPECT_NEAR((axis.omega_cross(omega, v) - omega * cross_product_3d(e, v)).norm(), 0., 1e-15);
  // −ω e × (ω e × r) and the azimuthal and radial parts of u.
  EXPECT_NEAR((axis.centrifugal(omega, off_axis) +
               omega * cross_product_3d(e, omega * cross_product_3d(e, r)))
                .norm(),
              0., 1e-14);
  const Tensor<1, 3> r_per = r - (r * e) * e;
  EXPECT_NEAR(axis.azimuthal(off_axis, w), omega * r_per.norm(), 1e-15);
  EXPECT_NEAR(axis.radial(off_axis, w), 0., 1e-15);
  EXPECT_NEAR(axis.radial(off_axis, r), r_per.norm(), 1e-15);
  // The moment e·(r × F) of a force; e·(r × F) = (e × r)·F.
  const Tensor<1, 3> F({0.4, 0.3, -1.2});
  EXPECT_NEAR(axis.moment(off_axis, F), e * cross_product_3d(r, F), 1e-15);
  EXPECT_NEAR(axis.moment(off_axis, F), axis.rigid_velocity(1., off_axis) * F, 1e-15);
}

TEST(RotationAxis, refuses_a_zero_direction_and_a_2d_axis_off_z)
{
  EXPECT_THROW(RotationAxis<3>({{0, 0, 0}}, {{0, 0, 0}}), ExcMessage);
  EXPECT_THROW(RotationAxis<2>({{0, 0, 0}}, {{1, 0, 0}}), ExcMessage);
  const RotationAxis<2> shifted({{0.1, -0.2, 0}}, {{0, 0, 5}});
  EXPECT_FALSE(shifted.is_standard());
  EXPECT_NEAR(shifted.radius(Point<2>(0.4, 0.2)), 0.5, 1e-15);
}
