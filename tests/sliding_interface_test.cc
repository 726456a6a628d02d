// Invariants of the mortar faces of the sliding interface, on face lists
// built directly from points on the interface circle / cylinder.
#include <gtest/gtest.h>

#include <gyre/interface/sliding_interface.h>

#include <cmath>
#include <random>

using namespace gyre;

namespace
{
  constexpr double R      = 0.1;
  constexpr double two_pi = 2 * M_PI;

  // n faces round the circle, the first vertex at angle phase.
  std::vector<InterfaceFace>
  ring_faces_2d(const unsigned int n, const double phase, const double cell_radius)
  {
    std::vector<InterfaceFace> faces;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double  a = phase + two_pi * i / n, b = phase + two_pi * (i + 1) / n;
        InterfaceFace f;
        f.cell             = i;
        f.cell_centroid[0] = cell_radius * std::cos(0.5 * (a + b));
        f.cell_centroid[1] = cell_radius * std::sin(0.5 * (a + b));
        f.polygon          = SlidingInterface<2>::parameter_polygon(
          {Point<2>(R * std::cos(a), R * std::sin(a)), Point<2>(R * std::cos(b), R * std::sin(b))});
        faces.push_back(f);
      }
    return faces;
  }

  // n_around x n_axial faces of a cylinder of height h, deal.II vertex order.
  std::vector<InterfaceFace>
  ring_faces_3d(const unsigned int n, const unsigned int n_axial, const double h,
                const double cell_radius)
  {
    std::vector<InterfaceFace> faces;
    for (unsigned int k = 0; k < n_axial; ++k)
      for (unsigned int i = 0; i < n; ++i)
        {
          const double a = two_pi * i / n, b = two_pi * (i + 1) / n;
          const double z0 = h * k / n_axial, z1 = h * (k + 1) / n_axial;
          InterfaceFace f;
          f.cell             = k * n + i;
          f.cell_centroid[0] = cell_radius * std::cos(0.5 * (a + b));
          f.cell_centroid[1] = cell_radius * std::sin(0.5 * (a + b));
          f.polygon          = SlidingInterface<3>::parameter_polygon(
            {Point<3>(R * std::cos(a), R * std::sin(a), z0),
             Point<3>(R * std::cos(b), R * std::sin(b), z0),
             Point<3>(R * std::cos(a), R * std::sin(a), z1),
             Point<3>(R * std::cos(b), R * std::sin(b), z1)});
          faces.push_back(f);
        }
    return faces;
  }

  // Per face of each side: Σ mortar measures vs face measure, and Σ mortar
  // area vectors vs the face's chordal area vector. Returns the worst
  // relative errors.
  template <int dim>
  std::pair<double, double>
  worst_face_sums(const SlidingInterface<dim> &interface, const double theta)
  {
    double worst_measure = 0, worst_vector = 0;
    for (const Part p : {Part::stator, Part::rotor})
      {
        const auto         &faces = interface.faces(p);
        const unsigned int  s     = static_cast<unsigned int>(p);
        std::vector<double> sum(faces.size(), 0.);
        std::vector<Tensor<1, dim>> vec(faces.size());
        for (const auto &m : interface.mortar_faces())
          {
            sum[m.face[s]] += m.measure;
            vec[m.face[s]] += m.area_vector;
          }
        for (unsigned int i = 0; i < faces.size(); ++i)
          {
            const double measure = interface.face_measure(p, i);
            worst_measure = std::max(worst_measure, std::abs(sum[i] - measure) / measure);
            // The face's own area vector: chord (2D) or chord x height (3D),
            // at the face's position (rotor faces turned by theta).
            const auto  &poly  = faces[i].polygon;
            const double shift = p == Part::rotor ? theta : 0.;
            const double a = poly.theta_min() + shift, b = poly.theta_max() + shift;
            double height = 1;
            if (dim == 3)
              {
                double lo = 1e100, hi = -1e100;
                for (unsigned int k = 0; k < poly.n; ++k)
                  {
                    lo = std::min(lo, poly.v[k][1]);
                    hi = std::max(hi, poly.v[k][1]);
                  }
                height = hi - lo;
              }
            Tensor<1, dim> chord;
            chord[0] = R * (std::sin(b) - std::sin(a)) * height;
            chord[1] = R * (std::cos(a) - std::cos(b)) * height;
            // Area vectors point from the stator into the rotor: outwards here.
            worst_vector = std::max(worst_vector, (vec[i] - chord).norm() / chord.norm());
          }
      }
    return {worst_measure, worst_vector};
  }

  template <int dim>
  double
  total_measure(const SlidingInterface<dim> &interface)
  {
    double t = 0;
    for (const auto &m : interface.mortar_faces())
      t += m.measure;
    return t;
  }

  std::vector<double>
  test_angles(const unsigned int n_stator, const unsigned int n_rotor)
  {
    std::vector<double> angles = {0., two_pi / n_rotor, two_pi / n_stator, 3 * two_pi / 64,
                                  -two_pi / n_stator, 7 * two_pi + 0.3};
    // Slivers: one side's vertices a fraction 1e-9 (and 1e-11) of a face
    // away from the other side's.
    for (const double eps : {1e-9, -1e-9, 1e-11})
      angles.push_back(eps * two_pi / n_stator);
    std::mt19937                           gen(42);
    std::uniform_real_distribution<double> uniform(-10., 10.);
    for (unsigned int i = 0; i < 20; ++i)
      angles.push_back(uniform(gen));
    return angles;
  }
} // namespace

TEST(SlidingInterface2d, mortar_measures_sum_to_face_measure_at_any_angle)
{
  SlidingInterface<2> interface(R);
  interface.set_faces(ring_faces_2d(192, 0., 0.5 * R), ring_faces_2d(256, 0., 1.1 * R));
  for (const double theta : test_angles(192, 256))
    {
      interface.update(theta);
      const auto [measure, vector] = worst_face_sums(interface, theta);
      EXPECT_LE(measure, 1e-12) << "theta = " << theta;
      EXPECT_LE(vector, 1e-12) << "theta = " << theta;
      // A sorted sweep makes at most one piece per breakpoint.
      EXPECT_LE(interface.mortar_faces().size(), 192u + 256u + 2u);
    }
}

TEST(SlidingInterface2d, mortar_faces_tile_the_whole_interface)
{
  SlidingInterface<2> interface(R);
  interface.set_faces(ring_faces_2d(192, 0.01, 0.5 * R), ring_faces_2d(256, 0., 1.1 * R));
  for (const double theta : test_angles(192, 256))
    {
      interface.update(theta);
      EXPECT_NEAR(total_measure(interface), two_pi * R, 1e-13 * two_pi * R);
      // Every point of the circle lies in exactly one mortar face.
      std::vector<std::pair<double, double>> pieces;
      for (const auto &m : interface.mortar_faces())
        {
          const double mid  = std::atan2(m.centroid[1], m.centroid[0]);
          const double half = 0.5 * m.measure / R;
          pieces.emplace_back(mid - half, mid + half);
        }
      std::mt19937                           gen(7);
      std::uniform_real_distribution<double> uniform(-M_PI, M_PI);
      for (unsigned int k = 0; k < 200; ++k)
        {
          const double x     = uniform(gen);
          unsigned int count = 0;
          for (const auto &[a, b] : pieces)
            for (const double shift : {-two_pi, 0., two_pi})
              count += (x + shift >= a && x + shift < b);
          EXPECT_EQ(count, 1u) << "theta = " << theta << ", point " << x;
        }
      // Normals point from the stator (inside) into the rotor (outside).
      for (const auto &m : interface.mortar_faces())
        EXPECT_GT(m.area_vector * m.centroid, 0.);
    }
}

TEST(SlidingInterface2d, conforming_angle_gives_one_mortar_per_face)
{
  SlidingInterface<2> interface(R);
  interface.set_faces(ring_faces_2d(64, 0., 0.5 * R), ring_faces_2d(64, 0., 1.1 * R));
  for (const int k : {0, 1, 5, -3, 64 * 3 + 2})
    {
      interface.update(k * two_pi / 64);
      EXPECT_EQ(interface.mortar_faces().size(), 64u) << "k = " << k;
      for (const auto &m : interface.mortar_faces())
        EXPECT_NEAR(m.measure, two_pi * R / 64, 1e-13);
    }
}

TEST(SlidingInterface3d, mortar_measures_sum_to_face_measure_at_any_angle)
{
  SlidingInterface<3> interface(R);
  // Non-matching round the cylinder and along it.
  interface.set_faces(ring_faces_3d(48, 5, 0.1, 0.5 * R), ring_faces_3d(64, 7, 0.1, 1.1 * R));
  for (const double theta : test_angles(48, 64))
    {
      interface.update(theta);
      const auto [measure, vector] = worst_face_sums(interface, theta);
      EXPECT_LE(measure, 1e-12) << "theta = " << theta;
      EXPECT_LE(vector, 1e-12) << "theta = " << theta;
      EXPECT_NEAR(total_measure(interface), two_pi * R * 0.1, 1e-13);
      EXPECT_LE(interface.mortar_faces().size(), (48u + 64u + 2u) * (5u + 7u));
    }
}

TEST(SlidingInterface3d, rotor_inside_gives_inward_normals)
{
  SlidingInterface<3> interface(R);
  interface.set_faces(ring_faces_3d(32, 2, 0.1, 1.5 * R), ring_faces_3d(40, 3, 0.1, 0.5 * R));
  interface.update(0.123);
  for (const auto &m : interface.mortar_faces())
    {
      Tensor<1, 3> radial = m.centroid;
      radial[2]           = 0;
      EXPECT_LT(m.area_vector * radial, 0.);
    }
}

TEST(ClipPolygon, overlapping_squares_and_touching_squares)
{
  ParameterPolygon a, b;
  a.n = b.n = 4;
  a.v       = {{{{0, 0}}, {{1, 0}}, {{1, 1}}, {{0, 1}}}};
  b.v       = {{{{0.5, 0.5}}, {{1.5, 0.5}}, {{1.5, 1.5}}, {{0.5, 1.5}}}};
  EXPECT_NEAR(clip_polygon(a, b).parameter_measure(3), 0.25, 1e-15);
  // Sharing only an edge: no area.
  b.v = {{{{1, 0}}, {{2, 0}}, {{2, 1}}, {{1, 1}}}};
  EXPECT_NEAR(clip_polygon(a, b).parameter_measure(3), 0., 1e-15);
  // One inside the other.
  b.v = {{{{0.25, 0.25}}, {{0.5, 0.25}}, {{0.5, 0.5}}, {{0.25, 0.5}}}};
  EXPECT_NEAR(clip_polygon(a, b).parameter_measure(3), 0.0625, 1e-15);
}
