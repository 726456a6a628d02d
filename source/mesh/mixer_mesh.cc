#include <gyre/mesh/extrusion.h>
#include <gyre/mesh/mixer_mesh.h>

#include <deal.II/base/numbers.h>

#include <cmath>
#include <string>

namespace gyre
{
  namespace
  {
    using mesh_internal::append_levels;
    using mesh_internal::extrude;
    using mesh_internal::Section;

    /// The O-grid's lines around the axis: n_b cells across each blade and
    /// n_q in each quarter between the blades, counter-clockwise from the
    /// side y = -t/2 of the blade along +x.
    struct BladeLines
    {
      double       half_thickness;
      unsigned int n_b, n_q;

      unsigned int
      size() const
      {
        return 2 * n_b + 4 * n_q;
      }

      /// Angle of line l at radius r.
      double
      angle(const unsigned int l, const double r) const
      {
        const double pi = numbers::PI, h = half_thickness;
        const double side = std::asin(h / r); // the blade's side y = h
        auto quarter      = [&](const double start, const unsigned int j) {
          return start + (0.5 * pi - side) * j / n_q;
        };
        if (l <= n_b)
          return std::asin((-h + 2. * h * l / n_b) / r);
        if (l <= n_b + n_q)
          return quarter(side, l - n_b);
        if (l <= n_b + 2 * n_q)
          return quarter(0.5 * pi, l - n_b - n_q);
        if (l <= 2 * n_b + 2 * n_q)
          return pi - std::asin((h - 2. * h * (l - n_b - 2 * n_q) / n_b) / r);
        if (l <= 2 * n_b + 3 * n_q)
          return quarter(pi + side, l - 2 * n_b - 2 * n_q);
        return quarter(1.5 * pi, l - 2 * n_b - 3 * n_q);
      }

      /// Whether the cell between lines l and l + 1 lies across a blade.
      bool
      across_blade(const unsigned int l) const
      {
        return l < n_b || (l >= n_b + 2 * n_q && l < 2 * n_b + 2 * n_q);
      }
    };

    /// Rings of quads between the radii, each vertex on its circle at its
    /// line's angle there (or, with `angle_radius` > 0, at the angle the
    /// line has on that circle).
    Section
    o_grid(const BladeLines &lines, const std::vector<double> &radii, const double angle_radius)
    {
      Section            s;
      const unsigned int n = lines.size();
      for (const double r : radii)
        for (unsigned int l = 0; l < n; ++l)
          {
            const double phi = lines.angle(l, angle_radius > 0 ? angle_radius : r);
            s.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi));
          }
      for (unsigned int k = 0; k + 1 < radii.size(); ++k)
        for (unsigned int l = 0; l < n; ++l)
          {
            const unsigned int l1 = (l + 1) % n;
            s.quads.push_back({{k * n + l, (k + 1) * n + l, k * n + l1, (k + 1) * n + l1}});
          }
      return s;
    }

    void
    assign_mixer_boundary_ids(Triangulation<3> &tria, const MeshParameters &p)
    {
      const double tol = 1e-10 * p.outer_radius;
      mesh_internal::set_boundary_ids(tria, [&](const auto &all) {
        auto at_radius = [&](const double r) {
          return all([&](const Point<3> &x) { return std::abs(std::hypot(x[0], x[1]) - r) < tol; });
        };
        auto at_height = [&](const double z) {
          return all([&](const Point<3> &x) { return std::abs(x[2] - z) < tol; });
        };
        if (at_radius(p.interface_radius))
          return BoundaryIds::interface;
        if (at_radius(p.outer_radius))
          return BoundaryIds::outer_wall;
        if (at_radius(p.inner_radius))
          return BoundaryIds::inner_wall;
        if (at_height(0.))
          return BoundaryIds::bottom;
        if (at_height(p.height))
          return BoundaryIds::top;
        return BoundaryIds::blade;
      });
    }
  } // namespace

  void
  build_mixer_mesh(const MeshParameters &p, Triangulation<3> &stator, Triangulation<3> &rotor)
  {
    const double h = 0.5 * p.blade_thickness, r_s = p.inner_radius, r_t = p.blade_tip_radius;
    auto         text = [](const double x) { return std::to_string(x); };
    AssertThrow(0 < h && h < r_s,
                ExcMessage("Mesh type 'mixer': the blades ('Blade thickness' = " +
                           text(p.blade_thickness) + " m) must be thinner than the shaft ('Inner "
                           "radius' = " + text(r_s) + " m is its radius)"));
    AssertThrow(r_s < r_t && r_t < p.interface_radius && p.interface_radius < p.outer_radius,
                ExcMessage("Mesh type 'mixer': the radii must increase from the shaft to the "
                           "wall: 'Inner radius' < 'Blade tip radius' < 'Interface radius' < "
                           "'Outer radius' (the interface lies in the gap between the blade "
                           "tips and the wall)"));
    AssertThrow(0 < p.blade_bottom && p.blade_bottom < p.blade_top && p.blade_top < p.height,
                ExcMessage("Mesh type 'mixer': 0 < 'Blade bottom' < 'Blade top' < 'Height'"));
    AssertThrow(p.rotor_cells_around > 2 * p.blade_cells_across &&
                  (p.rotor_cells_around - 2 * p.blade_cells_across) % 4 == 0,
                ExcMessage("Mesh type 'mixer': 'Rotor cells around' less twice 'Blade cells "
                           "across' must be a positive multiple of 4 (the four quarters between "
                           "the blades)"));
    const unsigned int scale = 1u << p.refinements;
    const BladeLines   lines{h, p.blade_cells_across * scale,
                           (p.rotor_cells_around - 2 * p.blade_cells_across) * scale / 4};

    // Radii: shaft to tip halfway between uniform and geometric, then the
    // gap to the interface, then the stator's ring.
    const unsigned int  m = p.rotor_radial_cells * scale;
    const double        ratio = r_t / r_s;
    std::vector<double> radii;
    for (unsigned int k = 0; k <= m; ++k)
      {
        const double s = double(k) / m;
        radii.push_back(r_s + (r_t - r_s) * (0.5 * s + 0.5 * (std::pow(ratio, s) - 1) / (ratio - 1)));
      }
    radii.back() = r_t;
    for (unsigned int k = 1; k <= scale; ++k)
      radii.push_back(r_t + (p.interface_radius - r_t) * k / scale);
    std::vector<double> ring;
    append_levels(ring, p.interface_radius, p.outer_radius, p.stator_radial_cells * scale);

    std::vector<double> z;
    append_levels(z, 0., p.blade_bottom, scale);
    const unsigned int first_blade_layer = z.size() - 1;
    append_levels(z, p.blade_bottom, p.blade_top, p.rotor_axial_cells * scale);
    const unsigned int end_blade_layer = z.size() - 1;
    append_levels(z, p.blade_top, p.height, p.stator_axial_cells * scale);

    const Section      section = o_grid(lines, radii, 0.);
    const unsigned int n       = lines.size();
    extrude(section, z,
            [&](const unsigned int q, const unsigned int k) {
              const bool in_blade = q / n < m && lines.across_blade(q % n) &&
                                    k >= first_blade_layer && k < end_blade_layer;
              return !in_blade;
            },
            rotor);
    // The ring's lines keep the angles they have on the interface.
    extrude(o_grid(lines, ring, p.interface_radius), z,
            [](unsigned int, unsigned int) { return true; }, stator);
    for (Triangulation<3> *t : {&stator, &rotor})
      assign_mixer_boundary_ids(*t, p);
  }
} // namespace gyre
