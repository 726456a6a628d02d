#include <gyre/physics/wall_condition.h>

#include <algorithm>
#include <cmath>

namespace gyre
{
  JohnsonJacksonWall::JohnsonJacksonWall(const double specularity,
                                         const double wall_restitution,
                                         const double wall_friction_angle,
                                         const double rho_p,
                                         const double alpha_max)
    : specularity(specularity)
    , wall_restitution(wall_restitution)
    , tan_friction(std::tan(wall_friction_angle * M_PI / 180))
    , rho_p(rho_p)
    , alpha_max(alpha_max)
  {}

  double
  JohnsonJacksonWall::slip_coefficient(const ParticleWallState &s) const
  {
    const double theta = 2. / 3. * s.q2p;
    return M_PI * std::sqrt(3.) / 6. * specularity * s.alpha_p / alpha_max * rho_p * s.g0 *
           std::sqrt(theta);
  }

  double
  JohnsonJacksonWall::dissipation_factor(const ParticleWallState &s) const
  {
    // (√3π/4)(1 − e_w²)(α_p/α_max) ρ_p g0 Θ^{3/2}, Θ^{3/2} = (2/3)^{3/2} q2p^{3/2}.
    return std::sqrt(3.) * M_PI / 4. * (1 - wall_restitution * wall_restitution) * s.alpha_p /
           alpha_max * rho_p * s.g0 * std::pow(2. / 3., 1.5);
  }

  double
  JohnsonJacksonWall::dissipation(const ParticleWallState &s) const
  {
    return dissipation_factor(s) * std::pow(s.q2p, 1.5);
  }

  WallTraction
  JohnsonJacksonWall::traction(const ParticleWallState &s,
                               const double             conductance,
                               const double             w) const
  {
    const double G = conductance, C = slip_coefficient(s);
    const double drive = G * w - s.frictional_pressure * tan_friction;
    WallTraction out;
    // (G + C_s = 0: nothing holds the particles, they slip freely.)
    const double resist = G + C;
    out.slip          = drive > 0 ? (resist > 0 ? drive / resist : w) : 0.;
    out.traction      = G * (w - out.slip);
    // At w = 0 the limit w → 0+: stuck under any friction, else G/(G + C_s).
    const double friction = s.frictional_pressure * tan_friction;
    out.slip_fraction = w > 0        ? out.slip / w :
                        friction > 0 ? 0. :
                        resist > 0   ? G / resist :
                                       1.;
    out.production    = C * out.slip * out.slip;
    return out;
  }
} // namespace gyre
