#include <deal.II/base/numbers.h>

#include <gyre/physics/kinetic_theory.h>

#include <cmath>

namespace gyre
{
  template <typename Number>
  BasicKineticTheoryOutputs<Number>
  simonin_kinetic_theory(const BasicKineticTheoryInputs<Number> &in)
  {
    using std::sqrt;
    const double pi = dealii::numbers::PI;
    const Number a = in.alpha_p, e = in.e_c, q = in.q2p, g0 = in.g0, d = in.d_p;
    BasicKineticTheoryOutputs<Number> out;
    out.pressure       = 2. / 3. * a * in.rho_p * q * (1 + 2 * a * g0 * (1 + e));
    out.dpressure_dalpha =
      2. / 3. * in.rho_p * q * (1 + 4 * a * g0 * (1 + e) + 2 * a * a * in.dg0_dalpha * (1 + e));
    out.bulk_viscosity = 4. / 3. * a * a * in.rho_p * d * g0 * (1 + e) * sqrt(2 * q / (3 * pi));
    const Number n_p   = 6 * a / (pi * d * d * d);
    out.inverse_tau_c  = 4 * g0 * n_p * d * d * sqrt(2 * pi / 3 * q);
    const Number sigma_c = (1 + e) * (3 - e) / 5, Phi_c = 2 * (1 + e) * (3 * e - 1) / 5;
    const Number phi_c = 3. / 5. * (1 + e) * (1 + e) * (2 * e - 1), xi_c = (1 + e) * (49 - 33 * e) / 100;
    // Written with 1/τ^F_gp, so that the limit without drag (1/τ^F → 0)
    // is the plain kinetic theory rather than 0/0.
    const Number inv_tf = in.inverse_tau, inv_tc = out.inverse_tau_c;
    const Number nu0    = (1. / 3. * q * (1 + a * g0 * Phi_c)) / (inv_tf + sigma_c / 2 * inv_tc);
    // x = ν⁰ γ² τ_c/(σ_c q), written with 1/τ_c (→ 0 without collisions);
    // β = 2/(1 + √(1 + 4x)) has no cancellation as x → 0.
    const Number restoring = sigma_c * inv_tc * q, producing = nu0 * in.shear_rate_squared;
    out.anisotropy         = producing <= 0 ? 1. :
                             restoring <= 0 ? 0. :
                                              2. / (1 + sqrt(1 + 4 * producing / restoring));
    out.nu_kinetic         = out.anisotropy * nu0;
    out.nu_collisional = 4. / 5. * a * g0 * (1 + e) * (out.nu_kinetic + d * sqrt(2 * q / (3 * pi)));
    out.viscosity      = a * in.rho_p * (out.nu_kinetic + out.nu_collisional);
    out.K_kinetic =
      (5. / 9. * 2. / 3. * q * (1 + a * g0 * phi_c)) / (inv_tf + 5. / 9. * xi_c * inv_tc);
    out.K_collisional =
      a * g0 * (1 + e) * (6. / 5. * out.K_kinetic + 4. / 3. * d * sqrt(2 * q / (3 * pi)));
    out.dissipation = a * in.rho_p * (1 - e * e) * q / 3. * out.inverse_tau_c;
    return out;
  }

  KineticTheoryOutputs
  simonin_kinetic_theory(const KineticTheoryInputs &in)
  {
    return simonin_kinetic_theory<double>(in);
  }

  template BasicKineticTheoryOutputs<double>
  simonin_kinetic_theory<double>(const BasicKineticTheoryInputs<double> &);
  template BasicKineticTheoryOutputs<ADNumber>
  simonin_kinetic_theory<ADNumber>(const BasicKineticTheoryInputs<ADNumber> &);
} // namespace gyre
