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
  ParameterPolygon::y_min() const
  {
    double t = v[0][1];
    for (unsigned int i = 1; i < n; ++i)
      t = std::min(t, v[i][1]);
    return t;
  }

  double
  ParameterPolygon::y_max() const
  {
    double t = v[0][1];
    for (unsigned int i = 1; i < n; ++i)
      t = std::max(t, v[i][1]);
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
                AssertThrow(out.n < out.v.size(), ExcMessage("clipped polygon too large"));
                out.v[out.n++] = p;
              }
            if ((sp >= 0) != (sq >= 0))
              {
                const double t = sp / (sp - sq);
                AssertThrow(out.n < out.v.size(), ExcMessage("clipped polygon too large"));
                out.v[out.n++] = {{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])}};
              }
          }
        if (out.n < 3)
          out.n = 0;
      }
    return out;
  }

  template <int dim>
  SlidingInterface<dim>::SlidingInterface(const double radius, const RotationAxis<dim> &axis)
    : R(radius)
    , axis(axis)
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
  ParameterPolygon
  SlidingInterface<dim>::disc_polygon(const std::vector<Point<dim>> &x,
                                      const double                   R,
                                      const double                   relative_tolerance)
  {
    const std::vector<unsigned int> cycle =
      x.size() == 4 ? std::vector<unsigned int>{0, 1, 3, 2} : std::vector<unsigned int>{0, 1, 2};
    ParameterPolygon q;
    q.n = cycle.size();
    for (unsigned int i = 0; i < q.n; ++i)
      q.v[i] = {{x[cycle[i]][0], x[cycle[i]][1]}};
    if (q.parameter_measure(3) < 0)
      std::reverse(q.v.begin(), q.v.begin() + q.n);
    // Replace every rim chord a→b by the tangents a→t→b.
    const double     tol = relative_tolerance * R;
    ParameterPolygon p;
    for (unsigned int i = 0; i < q.n; ++i)
      {
        const auto &a = q.v[i], &b = q.v[(i + 1) % q.n];
        p.v[p.n++]    = a;
        if (std::abs(std::hypot(a[0], a[1]) - R) < tol && std::abs(std::hypot(b[0], b[1]) - R) < tol)
          {
            const double ta = std::atan2(a[1], a[0]), tb = std::atan2(b[1], b[0]);
            double       d  = tb - ta;
            if (d > numbers::PI)
              d -= two_pi;
            else if (d < -numbers::PI)
              d += two_pi;
            const double mid = ta + 0.5 * d, r = R / std::cos(0.5 * d);
            p.v[p.n++]       = {{r * std::cos(mid), r * std::sin(mid)}};
          }
      }
    return p;
  }

  template <int dim>
  std::pair<double, std::array<double, 2>>
  SlidingInterface<dim>::area_inside_circle(const ParameterPolygon &poly, const double R)
  {
    // Sum over the edges of the signed triangle (0, p, q) ∩ disc: the edge is
    // cut where it crosses the circle; inside pieces give triangles, outside
    // pieces circular sectors.
    double a = 0, cx = 0, cy = 0;
    for (unsigned int e = 0; e < poly.n; ++e)
      {
        const auto  &p = poly.v[e], &q = poly.v[(e + 1) % poly.n];
        const double dx = q[0] - p[0], dy = q[1] - p[1];
        const double A = dx * dx + dy * dy, B = 2 * (p[0] * dx + p[1] * dy),
                     C = p[0] * p[0] + p[1] * p[1] - R * R;
        std::array<double, 4> t{{0., 0., 0., 1.}};
        unsigned int          nt   = 1;
        const double          disc = B * B - 4 * A * C;
        if (A > 0 && disc > 0)
          {
            const double sq = std::sqrt(disc);
            for (const double r : {(-B - sq) / (2 * A), (-B + sq) / (2 * A)})
              if (r > 0 && r < 1)
                t[nt++] = r;
          }
        t[nt++] = 1.;
        for (unsigned int k = 0; k + 1 < nt; ++k)
          {
            const double u0 = t[k], u1 = t[k + 1];
            if (u1 <= u0)
              continue;
            const double x0 = p[0] + u0 * dx, y0 = p[1] + u0 * dy;
            const double x1 = p[0] + u1 * dx, y1 = p[1] + u1 * dy;
            const double um = 0.5 * (u0 + u1);
            const double xm = p[0] + um * dx, ym = p[1] + um * dy;
            const double cr = x0 * y1 - x1 * y0;
            if (xm * xm + ym * ym <= R * R)
              {
                a += 0.5 * cr;
                cx += 0.5 * cr * (x0 + x1) / 3.;
                cy += 0.5 * cr * (y0 + y1) / 3.;
              }
            else
              {
                const double alpha = std::atan2(cr, x0 * x1 + y0 * y1); // signed angle
                const double area  = 0.5 * R * R * alpha;
                a += area;
                if (std::abs(alpha) > 0)
                  {
                    const double bis = std::atan2(y0, x0) + 0.5 * alpha;
                    const double d   = 4. * R * std::sin(0.5 * alpha) / (3. * alpha);
                    cx += area * d * std::cos(bis);
                    cy += area * d * std::sin(bis);
                  }
              }
          }
      }
    return {a, {{a != 0 ? cx / a : 0., a != 0 ? cy / a : 0.}}};
  }

  template <int dim>
  void
  SlidingInterface<dim>::BinGrid::build(const std::vector<InterfaceFace> &faces,
                                        const std::vector<unsigned int>  &members,
                                        const bool                        per)
  {
    periodic = per;
    double w_x = 0, w_y = 0, lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    for (const unsigned int i : members)
      {
        const ParameterPolygon &p = faces[i].polygon;
        w_x  = std::max(w_x, p.theta_max() - p.theta_min());
        w_y  = std::max(w_y, p.y_max() - p.y_min());
        lo_x = std::min(lo_x, p.theta_min());
        hi_x = std::max(hi_x, p.theta_max());
        lo_y = std::min(lo_y, p.y_min());
        hi_y = std::max(hi_y, p.y_max());
      }
    if (periodic)
      {
        lo_x = 0;
        hi_x = two_pi;
      }
    nx = std::max(1, static_cast<int>((hi_x - lo_x) / std::max(w_x, 1e-300)));
    ny = std::max(1, static_cast<int>((hi_y - lo_y) / std::max(w_y, 1e-300)));
    nx = std::min(nx, 1 << 14);
    ny = std::min(ny, 1 << 14);
    x0 = lo_x;
    y0 = lo_y;
    dx = (hi_x - lo_x) / nx;
    dy = std::max(hi_y - lo_y, 1e-300) / ny;
    bins.assign(nx * ny, {});
    for (const unsigned int i : members)
      for_each_candidate(faces[i].polygon, [&](std::vector<unsigned int> &bin) { bin.push_back(i); });
  }

  template <int dim>
  template <typename F>
  void
  SlidingInterface<dim>::BinGrid::for_each_candidate(const ParameterPolygon &p, F &&f) const
  {
    const int i0 = static_cast<int>(std::floor((p.theta_min() - x0) / dx));
    const int i1 = static_cast<int>(std::floor((p.theta_max() - x0) / dx));
    const int j0 = std::clamp(static_cast<int>(std::floor((p.y_min() - y0) / dy)), 0, ny - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor((p.y_max() - y0) / dy)), 0, ny - 1);
    for (int i = i0; i <= i1; ++i)
      {
        int ii = i;
        if (periodic)
          ii = ((i % nx) + nx) % nx;
        else if (i < 0 || i >= nx)
          continue;
        for (int j = j0; j <= j1; ++j)
          f(const_cast<std::vector<unsigned int> &>(bins[ii * ny + j]));
      }
  }

  template <int dim>
  void
  SlidingInterface<dim>::set_faces(std::vector<InterfaceFace> s, std::vector<InterfaceFace> r)
  {
    stator = std::move(s);
    rotor  = std::move(r);
    mortars.clear();
    for (const int side : {0, 1})
      {
        const auto &faces = side == 0 ? stator : rotor;
        measure[side].resize(faces.size());
        for (unsigned int i = 0; i < faces.size(); ++i)
          measure[side][i] = faces[i].surface == InterfaceSurface::disc ?
                               area_inside_circle(faces[i].polygon, R).first :
                               R * faces[i].polygon.parameter_measure(dim);
      }
    surfaces.clear();
    if (dim == 2)
      return;
    // Group the faces by surface: the cylinder, then each disc by its z.
    auto surface_of = [&](const InterfaceFace &f) -> Surface & {
      for (auto &surface : surfaces)
        if (surface.kind == f.surface &&
            (f.surface == InterfaceSurface::cylinder || std::abs(surface.z - f.plane_z) <= 1e-8 * R))
          return surface;
      surfaces.push_back({f.surface, f.plane_z, {}, {}, {}});
      return surfaces.back();
    };
    for (unsigned int i = 0; i < stator.size(); ++i)
      surface_of(stator[i]).stator_faces.push_back(i);
    for (unsigned int i = 0; i < rotor.size(); ++i)
      surface_of(rotor[i]).rotor_faces.push_back(i);
    for (auto &surface : surfaces)
      {
        AssertThrow(!surface.stator_faces.empty() && !surface.rotor_faces.empty(),
                    ExcMessage(std::string("only one side has interface faces on the ") +
                               (surface.kind == InterfaceSurface::cylinder ?
                                  "cylinder r = " + std::to_string(R) :
                                  "disc z = " + std::to_string(surface.z)) +
                               ": the stator and the rotor do not meet there"));
        surface.grid.build(stator, surface.stator_faces,
                           surface.kind == InterfaceSurface::cylinder);
      }
    stamp.assign(stator.size(), 0);
    current_stamp = 0;
  }

  template <int dim>
  double
  SlidingInterface<dim>::face_measure(const Part p, const unsigned int i) const
  {
    return measure[static_cast<int>(p)][i];
  }

  template <int dim>
  double
  SlidingInterface<dim>::snap_tolerance() const
  {
    // Angles carry an absolute rounding error of a few ulp of 2π, whatever
    // the size of the faces.
    return std::max(snap_fraction * min_tangential_size() / R,
                    16. * std::numeric_limits<double>::epsilon() * two_pi);
  }

  template <int dim>
  double
  SlidingInterface<dim>::min_tangential_size() const
  {
    double s = std::numeric_limits<double>::max();
    for (const auto *side : {&stator, &rotor})
      for (const auto &f : *side)
        if (f.surface == InterfaceSurface::cylinder)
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
    // stator lies inside the cylinder, up when it lies below a disc.
    Point<dim> c_world;
    for (unsigned int d = 0; d < dim; ++d)
      c_world[d] = stator[is].cell_centroid[d];
    const Point<dim> c = axis.to_axis(c_world);
    if (dim == 3 && stator[is].surface == InterfaceSurface::disc)
      {
        const double sign           = c[dim - 1] < stator[is].plane_z ? 1. : -1.;
        const auto [area, centroid] = area_inside_circle(piece, R);
        // Tangent extensions of the two sides may overlap outside the disc.
        if (area <= snap_fraction * std::min(measure[0][is], measure[1][ir]))
          return;
        m.measure                   = area;
        m.centroid[0]               = centroid[0];
        m.centroid[1]               = centroid[1];
        m.centroid[dim - 1]         = stator[is].plane_z;
        m.area_vector[dim - 1]      = sign * area;
        to_world(m);
        mortars.push_back(m);
        return;
      }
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
    to_world(m);
    mortars.push_back(m);
  }

  template <int dim>
  void
  SlidingInterface<dim>::to_world(MortarFace<dim> &m) const
  {
    m.centroid    = axis.from_axis(m.centroid);
    m.area_vector = axis.vector_from_axis(m.area_vector);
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
    const double c = std::cos(theta), sn = std::sin(theta);
    for (const Surface &surface : surfaces)
      for (const unsigned int ir : surface.rotor_faces)
        {
          // The rotor polygon at the current angle.
          ParameterPolygon p = rotor[ir].polygon;
          if (surface.kind == InterfaceSurface::cylinder)
            p = normalise_polygon(shifted(p, shift));
          else
            for (unsigned int k = 0; k < p.n; ++k)
              p.v[k] = {{c * p.v[k][0] - sn * p.v[k][1], sn * p.v[k][0] + c * p.v[k][1]}};
          // Pieces of rounding-error size at conforming positions are
          // dropped (they carry < 1e-13 of a face).
          const double extent   = surface.kind == InterfaceSurface::cylinder ?
                                    two_pi * (p.y_max() - p.y_min()) :
                                    R * std::max(p.theta_max() - p.theta_min(), p.y_max() - p.y_min());
          const double smallest = std::max(snap_fraction * p.parameter_measure(dim),
                                           16. * std::numeric_limits<double>::epsilon() * extent);
          ++current_stamp;
          surface.grid.for_each_candidate(p, [&](const std::vector<unsigned int> &bin) {
            for (const unsigned int is : bin)
              {
                if (stamp[is] == current_stamp)
                  continue;
                stamp[is]                 = current_stamp;
                const ParameterPolygon &q = stator[is].polygon;
                for (const int k : {-1, 0, 1})
                  {
                    if (surface.kind == InterfaceSurface::disc && k != 0)
                      continue;
                    const double d = k * two_pi;
                    if (p.theta_max() + d <= q.theta_min() || p.theta_min() + d >= q.theta_max() ||
                        p.y_max() <= q.y_min() || p.y_min() >= q.y_max())
                      continue;
                    const ParameterPolygon piece = clip_polygon(shifted(p, d), q);
                    if (piece.n >= 3 && piece.parameter_measure(dim) > smallest)
                      add_mortar(is, ir, piece);
                  }
              }
          });
        }
  }

  template class SlidingInterface<2>;
  template class SlidingInterface<3>;
} // namespace gyre
