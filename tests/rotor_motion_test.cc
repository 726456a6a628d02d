#include <gtest/gtest.h>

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
  const Tensor<1, 2> y = RotorMotion::rotate<2>(x, motion.angle());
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
