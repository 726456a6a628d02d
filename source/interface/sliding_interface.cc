#include <deal.II/base/exceptions.h>

#include <gyre/interface/sliding_interface.h>

#include <algorithm>
#include <cmath>

namespace gyre
{
  namespace
  {
    constexpr double two_pi = 2. * numbers::PI;

    /// Angle in [0, 2π).
    double
    normalised(double a)
    {
      a = std::fmod(a, two_pi);
      if (a < 0)
        a += two_pi;
      if (a >= two_pi)
        a -= two_pi;
      return a;
    }

    /// sin(x)/x, accurate for small x.
    double
    sinc(const double x)
    {
      return std::abs(x) < 1e-4 ? 1. - x * x / 6. : std::sin(x) / x;
    }

    /// Shift the θ of a polygon by a constant.
    ParameterPolygon
    shifted(ParameterPolygon p, const double d)
    {
      for (unsigned int i = 0; i < p.n; ++i)
        p.v[i][0] += d;
      return p;
    }

    /// Shift so that θ_min lies in [0, 2π).
    ParameterPolygon
    normalise_polygon(const ParameterPolygon &p)
    {
      const double t0 = p.theta_min();
      return shifted(p, normalised(t0) - t0);
    }
  } // namespace

  double
  ParameterPolygon::theta_min() const
  {
    double t = v[0][0];
    for (unsigned int i = 1; i < n; ++i)
      t = std::min(t, v[i][0]);
    return t;
  }

  double
  ParameterPolygon::theta_max() const
  {
    double t = v[0][0];
    for (unsigned int i = 1; i < n; ++i)
      t = std::max(t, v[i][0]);
    return t;
  }

  double
  ParameterPolygon::parameter_measure(const int dim) const
  {
    if (dim == 2)
      return v[1][0] - v[0][0];
    double a = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        const auto &p = v[i], &q = v[(i + 1) % n];
        a += p[0] * q[1] - q[0] * p[1];
      }
    return 0.5 * a;
  }

  ParameterPolygon
  clip_polygon(const ParameterPolygon &subject, const ParameterPolygon &clip)
  {
    ParameterPolygon out = subject;
    for (unsigned int e = 0; e < clip.n && out.n > 0; ++e)
      {
        const auto &a = clip.v[e], &b = clip.v[(e + 1) % clip.n];
        // Signed distance (times |b − a|) of a point to the left of a→b.
        auto side = [&](const std::array<double, 2> &p) {
          return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        };
        ParameterPolygon in = out;
        out.n               = 0;
        for (unsigned int i = 0; i < in.n; ++i)
          {
            const auto  &p = in.v[i], &q = in.v[(i + 1) % in.n];
            const double sp = side(p), sq = side(q);
            if (sp >= 0)
              {
                AssertIndexRange(out.n, out.v.size());
                out.v[out.n++] = p;
              }
            if ((sp >= 0) != (sq >= 0))
              {
                const double t = sp / (sp - sq);
                AssertIndexRange(out.n, out.v.size());
                out.v[out.n++] = {{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])}};
              }
          }
        if (out.n < 3)
          out.n = 0;
      }
    return out;
  }

  template <int dim>
  SlidingInterface<dim>::SlidingInterface(const double radius)
    : R(radius)
  {}

  template <int dim>
  ParameterPolygon
  SlidingInterface<dim>::parameter_polygon(const std::vector<Point<dim>> &x)
  {
    ParameterPolygon p;
    if (dim == 2)
      {
        Assert(x.size() == 2, ExcInternalError());
        double a = normalised(std::atan2(x[0][1], x[0][0]));
        double b = normalised(std::atan2(x[1][1], x[1][0]));
        // Order the ends counter-clockwise along the shorter arc.
        double d = b - a;
        if (d > numbers::PI)
          d -= two_pi;
        else if (d < -numbers::PI)
          d += two_pi;
        if (d < 0)
          std::swap(a, b);
        if (b < a)
          b += two_pi;
        p.n    = 2;
        p.v[0] = {{a, 0.}};
        p.v[1] = {{b, 0.}};
        return p;
      }
    // 3D: deal.II's face vertex order 0,1,3,2 runs round the quadrilateral
    // (a triangle, 3 vertices, is taken as it comes).
    const std::vector<unsigned int> cycle =
      x.size() == 4 ? std::vector<unsigned int>{0, 1, 3, 2} : std::vector<unsigned int>{0, 1, 2};
    const double t_ref = std::atan2(x[cycle[0]][1], x[cycle[0]][0]);
    p.n                = cycle.size();
    for (unsigned int i = 0; i < p.n; ++i)
      {
        const Point<dim> &q = x[cycle[i]];
        double            t = std::atan2(q[1], q[0]);
        // Unwrap relative to the first vertex: a face spans less than π.
        if (t - t_ref > numbers::PI)
          t -= two_pi;
        else if (t - t_ref < -numbers::PI)
          t += two_pi;
        p.v[i] = {{t, q[dim - 1]}};
      }
    if (p.parameter_measure(dim) < 0)
      std::reverse(p.v.begin(), p.v.begin() + p.n);
    return normalise_polygon(p);
  }

  template <int dim>
  void
  SlidingInterface<dim>::set_faces(std::vector<InterfaceFace> s, std::vector<InterfaceFace> r)
  {
    stator = std::move(s);
    rotor  = std::move(r);
    mortars.clear();
    if (dim == 2 || stator.empty())
      return;

    double w_theta = 0, w_z = 0, z_max = -std::numeric_limits<double>::max();
    z_min = std::numeric_limits<double>::max();
    for (const auto &f : stator)
      {
        w_theta = std::max(w_theta, f.polygon.theta_max() - f.polygon.theta_min());
        double lo = std::numeric_limits<double>::max(), hi = -lo;
        for (unsigned int i = 0; i < f.polygon.n; ++i)
          {
            lo = std::min(lo, f.polygon.v[i][1]);
            hi = std::max(hi, f.polygon.v[i][1]);
          }
        w_z   = std::max(w_z, hi - lo);
        z_min = std::min(z_min, lo);
        z_max = std::max(z_max, hi);
      }
    n_bins_theta = std::max(1u, static_cast<unsigned int>(two_pi / w_theta));
    n_bins_z     = std::max(1u, static_cast<unsigned int>((z_max - z_min) / w_z));
    bin_dz       = (z_max - z_min) / n_bins_z;
    bins.assign(n_bins_theta * n_bins_z, {});
    stamp.assign(stator.size(), 0);
    current_stamp = 0;
    for (unsigned int i = 0; i < stator.size(); ++i)
      {
        const ParameterPolygon &p  = stator[i].polygon;
        double                  lo = std::numeric_limits<double>::max(), hi = -lo;
        for (unsigned int k = 0; k < p.n; ++k)
          {
            lo = std::min(lo, p.v[k][1]);
            hi = std::max(hi, p.v[k][1]);
          }
        const int t0 = static_cast<int>(std::floor(p.theta_min() / two_pi * n_bins_theta));
        const int t1 = static_cast<int>(std::floor(p.theta_max() / two_pi * n_bins_theta));
        const int z0 = std::clamp(static_cast<int>(std::floor((lo - z_min) / bin_dz)), 0, int(n_bins_z) - 1);
        const int z1 = std::clamp(static_cast<int>(std::floor((hi - z_min) / bin_dz)), 0, int(n_bins_z) - 1);
        for (int t = t0; t <= t1; ++t)
          for (int z = z0; z <= z1; ++z)
            bins[((t % int(n_bins_theta)) + n_bins_theta) % n_bins_theta * n_bins_z + z]
              .push_back(i);
      }
  }

  template <int dim>
  double
  SlidingInterface<dim>::face_measure(const Part p, const unsigned int i) const
  {
    return R * faces(p)[i].polygon.parameter_measure(dim);
  }

  template <int dim>
  double
  SlidingInterface<dim>::snap_tolerance() const
  {
    return snap_fraction * min_tangential_size() / R;
  }

  template <int dim>
  double
  SlidingInterface<dim>::min_tangential_size() const
  {
    double s = std::numeric_limits<double>::max();
    for (const auto *side : {&stator, &rotor})
      for (const auto &f : *side)
        s = std::min(s, R * (f.polygon.theta_max() - f.polygon.theta_min()));
    return s;
  }

  template <int dim>
  void
  SlidingInterface<dim>::add_mortar(const unsigned int      is,
                                    const unsigned int      ir,
                                    const ParameterPolygon &piece)
  {
    MortarFace<dim> m;
    m.face = {{is, ir}};
    m.cell = {{stator[is].cell, rotor[ir].cell}};
    // The normal points from the stator into the rotor: outwards when the
    // stator lies inside the interface.
    const auto  &c    = stator[is].cell_centroid;
    const double sign = std::hypot(c[0], c[1]) < R ? 1. : -1.;
    if (dim == 2)
      {
        const double a = piece.v[0][0], b = piece.v[1][0];
        const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
        m.measure        = R * (b - a);
        m.centroid[0]    = R * std::cos(mid);
        m.centroid[1]    = R * std::sin(mid);
        // ∫ n ds over the arc = R (sin b − sin a, cos a − cos b).
        const double chord = 2. * R * std::sin(half);
        m.area_vector[0]   = sign * chord * std::cos(mid);
        m.area_vector[1]   = sign * chord * std::sin(mid);
      }
    else
      {
        // Area, centroid and ∫∫ (cos θ, sin θ) dθ dz by Green's theorem,
        // edge by edge; each edge integral of sin θ dz and −cos θ dz is exact
        // for θ linear along the edge.
        double a2 = 0, cx = 0, cy = 0, int_cos = 0, int_sin = 0;
        for (unsigned int i = 0; i < piece.n; ++i)
          {
            const auto  &p = piece.v[i], &q = piece.v[(i + 1) % piece.n];
            const double cr = p[0] * q[1] - q[0] * p[1];
            a2 += cr;
            cx += (p[0] + q[0]) * cr;
            cy += (p[1] + q[1]) * cr;
            const double mid = 0.5 * (p[0] + q[0]), half = 0.5 * (q[0] - p[0]);
            const double dz  = q[1] - p[1];
            int_cos += dz * std::sin(mid) * sinc(half);
            int_sin -= dz * std::cos(mid) * sinc(half);
          }
        const double area = 0.5 * a2;
        m.measure         = R * area;
        const double tc = cx / (3. * a2), zc = cy / (3. * a2);
        m.centroid[0]   = R * std::cos(tc);
        m.centroid[1]   = R * std::sin(tc);
        m.centroid[dim - 1] = zc;
        m.area_vector[0]    = sign * R * int_cos;
        m.area_vector[1]    = sign * R * int_sin;
      }
    mortars.push_back(m);
  }

  template <int dim>
  void
  SlidingInterface<dim>::update(const double theta)
  {
    mortars.clear();
    if (dim == 2)
      update_2d(theta);
    else
      update_3d(theta);
  }

  template <int dim>
  void
  SlidingInterface<dim>::update_2d(const double theta)
  {
    struct Piece
    {
      double       a, b;
      unsigned int face;
    };
    // Each side's faces tile the circle; cut the one across θ = 2π in two
    // and sort, giving a partition of [0, 2π) per side.
    auto pieces = [&](const std::vector<InterfaceFace> &faces, const double shift) {
      std::vector<Piece> out;
      out.reserve(faces.size() + 1);
      for (unsigned int i = 0; i < faces.size(); ++i)
        {
          const double a = normalised(faces[i].polygon.v[0][0] + shift);
          double       b = normalised(faces[i].polygon.v[1][0] + shift);
          if (b <= a)
            b += two_pi;
          if (b > two_pi)
            {
              out.push_back({a, two_pi, i});
              if (b - two_pi > 0)
                out.push_back({0., b - two_pi, i});
            }
          else
            out.push_back({a, b, i});
        }
      std::sort(out.begin(), out.end(), [](const Piece &x, const Piece &y) { return x.a < y.a; });
      return out;
    };
    const std::vector<Piece> s = pieces(stator, 0.), r = pieces(rotor, normalised(theta));
    // b − 2π above is not exactly the normalised angle of the same vertex;
    // use the next piece's start so that each side's pieces meet exactly.
    auto end_of = [](const std::vector<Piece> &p, const unsigned int i) {
      return i + 1 < p.size() ? p[i + 1].a : two_pi;
    };
    // Breakpoints of the two sides closer than round-off of the angles
    // (conforming positions) are taken as one, so that no piece is made of
    // rounding error alone; the pieces then tile [0, 2π) without gaps and
    // each face's pieces add up to it within that tolerance.
    const double snap = snap_tolerance();
    unsigned int i = 0, j = 0;
    double       cursor = 0;
    while (i < s.size() && j < r.size())
      {
        const double bs = end_of(s, i), br = end_of(r, j);
        const bool   same = std::abs(bs - br) <= snap;
        const double hi   = same ? bs : std::min(bs, br);
        if (hi > cursor)
          {
            ParameterPolygon piece;
            piece.n    = 2;
            piece.v[0] = {{cursor, 0.}};
            piece.v[1] = {{hi, 0.}};
            add_mortar(s[i].face, r[j].face, piece);
            cursor = hi;
          }
        if (same || bs < br)
          ++i;
        if (same || br < bs)
          ++j;
      }
  }

  template <int dim>
  void
  SlidingInterface<dim>::update_3d(const double theta)
  {
    const double shift = normalised(theta);
    for (unsigned int ir = 0; ir < rotor.size(); ++ir)
      {
        const ParameterPolygon p = normalise_polygon(shifted(rotor[ir].polygon, shift));
        double                 lo = std::numeric_limits<double>::max(), hi = -lo;
        for (unsigned int k = 0; k < p.n; ++k)
          {
            lo = std::min(lo, p.v[k][1]);
            hi = std::max(hi, p.v[k][1]);
          }
        ++current_stamp;
        const double rotor_measure = p.parameter_measure(dim);
        const double pa = p.theta_min(), pb = p.theta_max();
        const int    t0 = static_cast<int>(std::floor(pa / two_pi * n_bins_theta)) - 1;
        const int    t1 = static_cast<int>(std::floor(pb / two_pi * n_bins_theta)) + 1;
        const int z0 = std::clamp(static_cast<int>(std::floor((lo - z_min) / bin_dz)) - 1, 0, int(n_bins_z) - 1);
        const int z1 = std::clamp(static_cast<int>(std::floor((hi - z_min) / bin_dz)) + 1, 0, int(n_bins_z) - 1);
        for (int t = t0; t <= t1; ++t)
          for (int z = z0; z <= z1; ++z)
            for (const unsigned int is :
                 bins[((t % int(n_bins_theta)) + n_bins_theta) % n_bins_theta * n_bins_z + z])
              {
                if (stamp[is] == current_stamp)
                  continue;
                stamp[is]                 = current_stamp;
                const ParameterPolygon &q = stator[is].polygon;
                for (const int k : {-1, 0, 1})
                  {
                    const double d = k * two_pi;
                    if (pb + d <= q.theta_min() || pa + d >= q.theta_max())
                      continue;
                    const ParameterPolygon piece = clip_polygon(shifted(p, d), q);
                    // Pieces of rounding-error size at conforming positions
                    // are dropped (they carry < 1e-13 of a face).
                    if (piece.n >= 3 &&
                        piece.parameter_measure(dim) > snap_fraction * rotor_measure)
                      add_mortar(is, ir, piece);
                  }
              }
      }
  }

  template class SlidingInterface<2>;
  template class SlidingInterface<3>;
} // namespace gyre
