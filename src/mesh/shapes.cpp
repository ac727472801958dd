// The built-in demo shapes. Each is a structured triangulation of a simple domain (a box-sphere,
// a (theta, phi) torus grid, a hexagonal disk) whose vertices are then displaced by closed-form,
// deterministic functions: smooth Gaussian lobes for limbs and bumps, |x|-style terms for creases,
// a fixed hash-based value noise for scan-like roughness. Building the triangles on a structured
// grid keeps the connectivity trivially manifold and the cost linear (2M triangles in a fraction
// of a second); keeping every displacement along a ray from a fixed centre (or a monotone shift)
// keeps the surface free of self-intersections.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mesh/quad_grid.h"

namespace rectatlas::shapes {
namespace {

constexpr std::size_t kMinTriangles = 1000;
constexpr std::size_t kMaxTriangles = 2000000;

using Vec3 = Eigen::Vector3d;
using detail::add_quad;
using detail::idx;
using detail::Triangles;

// -- deterministic value noise ----------------------------------------------------------------

//! Integer lattice hash (coordinates mixed with large odd constants, then the lowbias32
//! finalizer): the same values on every platform and run, unlike std::hash or a seeded random
//! engine, and cheap enough for millions of noise samples.
std::uint32_t hash(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8DA6B343U ^
                    static_cast<std::uint32_t>(y) * 0xD8163841U ^
                    static_cast<std::uint32_t>(z) * 0xCB1AB31FU;
  h ^= h >> 16U;
  h *= 0x7FEB352DU;
  h ^= h >> 15U;
  h *= 0x846CA68BU;
  h ^= h >> 16U;
  return h;
}

//! Lattice value in [-1, 1].
double lattice(std::int64_t x, std::int64_t y, std::int64_t z) {
  return static_cast<double>(hash(x, y, z)) * (2.0 / 4294967295.0) - 1.0;
}

//! Quintic fade: C² across lattice cells, so the noise adds no creases of its own.
double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

//! Smooth value noise in [-1, 1].
double value_noise(const Vec3& p) {
  const double fx = std::floor(p.x());
  const double fy = std::floor(p.y());
  const double fz = std::floor(p.z());
  const auto x = static_cast<std::int64_t>(fx);
  const auto y = static_cast<std::int64_t>(fy);
  const auto z = static_cast<std::int64_t>(fz);
  const double u = fade(p.x() - fx);
  const double v = fade(p.y() - fy);
  const double w = fade(p.z() - fz);
  const auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const auto plane = [&](std::int64_t zz) {
    return lerp(lerp(lattice(x, y, zz), lattice(x + 1, y, zz), u),
                lerp(lattice(x, y + 1, zz), lattice(x + 1, y + 1, zz), u), v);
  };
  return lerp(plane(z), plane(z + 1), w);
}

//! Smooth value noise in [-1, 1] over the plane (half the lattice look-ups of the 3D one).
double value_noise(double px, double py) {
  const double fx = std::floor(px);
  const double fy = std::floor(py);
  const auto x = static_cast<std::int64_t>(fx);
  const auto y = static_cast<std::int64_t>(fy);
  const double u = fade(px - fx);
  const double v = fade(py - fy);
  const double a = lattice(x, y, 0) + (lattice(x + 1, y, 0) - lattice(x, y, 0)) * u;
  const double b = lattice(x, y + 1, 0) + (lattice(x + 1, y + 1, 0) - lattice(x, y + 1, 0)) * u;
  return a + (b - a) * v;
}

//! Fractal sum of value noise, amplitude halving and frequency doubling per octave; in [-2, 2].
double fbm(Vec3 p, int octaves) {
  double sum = 0.0;
  double amplitude = 1.0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * value_noise(p);
    // The odd offset decorrelates the octaves' lattices.
    p = p * 2.0 + Vec3(17.31, -9.71, 5.13);
    amplitude *= 0.5;
  }
  return sum;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// -- creature ---------------------------------------------------------------------------------

//! A smooth bump of the radius around a direction: height · (exp(-s²/width²) - exp(-9)) for the
//! chord s < 3 width, 0 beyond (the offset keeps it continuous at the cut-off).
struct Lobe {
  Vec3 dir;
  double height;
  double width;
};

//! Body-frame directions (x forward, y left, z up) before the body's ellipsoidal scaling.
std::vector<Lobe> creature_lobes() {
  const auto lobe = [](double x, double y, double z, double h, double w) {
    return Lobe{Vec3(x, y, z).normalized(), h, w};
  };
  return {
      lobe(0.8, 0.0, 0.6, 0.42, 0.38),       // head
      lobe(1.0, 0.0, 0.3, 0.3, 0.2),         // snout
      lobe(0.55, 0.3, 0.85, 0.3, 0.13),      // left ear
      lobe(0.55, -0.3, 0.85, 0.3, 0.13),     // right ear
      lobe(0.55, 0.4, -0.75, 0.72, 0.25),    // front left leg
      lobe(0.55, -0.4, -0.75, 0.72, 0.25),   // front right leg
      lobe(-0.55, 0.4, -0.75, 0.72, 0.27),   // hind left leg
      lobe(-0.55, -0.4, -0.75, 0.72, 0.27),  // hind right leg
      lobe(-1.0, 0.0, 0.35, 0.45, 0.2),      // tail
      lobe(0.0, 0.0, -1.0, -0.1, 0.45),      // belly hollow
      lobe(-0.75, 0.0, 0.5, 0.12, 0.35),     // haunch
  };
}

//! Radius of the creature along unit direction d (before the ellipsoidal scaling). Always > 0,
//! so the surface is star-shaped around the origin and cannot intersect itself.
double creature_radius(const Vec3& d, const std::vector<Lobe>& lobes) {
  constexpr double kCut = 9.0;
  const double tail = std::exp(-kCut);
  double r = 1.0;
  for (const Lobe& l : lobes) {
    const double s2 = (d - l.dir).squaredNorm() / (l.width * l.width);
    if (s2 < kCut) r += l.height * (std::exp(-s2) - tail);
  }
  // A crest along the spine: |d.y| makes a crease in the plane y = 0, limited to the back.
  const double back = smoothstep(0.15, 0.55, d.z()) * smoothstep(-0.9, -0.3, d.x()) *
                      (1.0 - smoothstep(0.2, 0.6, d.x()));
  if (back > 0.0) r += 0.09 * back * std::exp(-std::abs(d.y()) / 0.12);
  // Scan-like roughness.
  r += 0.008 * fbm(d * 5.0, 3);
  return r;
}

//! Subdivision counts (a, b, c) of the box [-1, 1]³ along x, y, z whose surface has
//! 2 (ab + bc + ca) quads, i.e. 4 (ab + bc + ca) triangles, closest to the target, with the counts
//! about proportional to the body's extents so the triangles come out near-isotropic.
std::array<std::size_t, 3> box_counts(std::size_t target, const Vec3& extent) {
  const double e = extent.x() * extent.y() + extent.y() * extent.z() + extent.z() * extent.x();
  const double k = std::sqrt(static_cast<double>(target) / (4.0 * e));
  std::array<std::size_t, 3> best{};
  double best_error = -1.0;
  for (int m = 0; m < 8; ++m) {
    std::array<std::size_t, 3> n{};
    for (int i = 0; i < 3; ++i) {
      const double f = std::floor(k * extent[i]) + static_cast<double>((m >> i) & 1);
      n[static_cast<std::size_t>(i)] = static_cast<std::size_t>(std::max(1.0, f));
    }
    const double tri = 4.0 * static_cast<double>(n[0] * n[1] + n[1] * n[2] + n[2] * n[0]);
    const double error = std::abs(tri - static_cast<double>(target));
    if (best_error < 0.0 || error < best_error) {
      best_error = error;
      best = n;
    }
  }
  return best;
}

Mesh creature(std::size_t target) {
  const Vec3 scale(1.35, 0.85, 0.85);
  const std::array<std::size_t, 3> n = box_counts(target, scale);
  // Directions: the box surface lattice mapped to the sphere with the equiangular (tan) warp,
  // which spreads cube-sphere cells far more evenly than central projection alone.
  std::vector<Vec3> dirs;
  dirs.reserve(2 * (n[0] * n[1] + n[1] * n[2] + n[2] * n[0]) + 2);
  std::unordered_map<std::uint64_t, Index> edge_points;
  const auto warp = [&](std::size_t axis, std::size_t i) {
    const double c = 2.0 * static_cast<double>(i) / static_cast<double>(n[axis]) - 1.0;
    return std::tan(c * std::numbers::pi / 4.0);
  };
  const auto vertex = [&](const std::array<std::size_t, 3>& l) {
    int extremes = 0;
    for (std::size_t a = 0; a < 3; ++a) extremes += (l[a] == 0 || l[a] == n[a]) ? 1 : 0;
    const auto make = [&] {
      dirs.push_back(Vec3(warp(0, l[0]), warp(1, l[1]), warp(2, l[2])).normalized());
      return idx(dirs.size() - 1);
    };
    // Only points on the box's edges are shared between sides; they are few (4 (a + b + c)).
    if (extremes < 2) return make();
    const std::uint64_t key = (static_cast<std::uint64_t>(l[0]) << 42U) |
                              (static_cast<std::uint64_t>(l[1]) << 21U) |
                              static_cast<std::uint64_t>(l[2]);
    const auto [it, inserted] = edge_points.try_emplace(key, 0);
    if (inserted) it->second = make();
    return it->second;
  };
  std::vector<std::vector<Index>> sides;
  std::vector<std::array<std::size_t, 3>> side_axes;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    for (std::size_t high = 0; high < 2; ++high) {
      // e_u × e_v = e_axis: (u, v) counter-clockwise seen from +axis; swapped on the low side.
      std::size_t u = (axis + 1) % 3;
      std::size_t v = (axis + 2) % 3;
      if (high == 0) std::swap(u, v);
      std::vector<Index> side((n[u] + 1) * (n[v] + 1));
      for (std::size_t b = 0; b <= n[v]; ++b) {
        for (std::size_t a = 0; a <= n[u]; ++a) {
          std::array<std::size_t, 3> l{};
          l[axis] = high * n[axis];
          l[u] = a;
          l[v] = b;
          side[b * (n[u] + 1) + a] = vertex(l);
        }
      }
      sides.push_back(std::move(side));
      side_axes.push_back({u, v, axis});
    }
  }
  const std::vector<Lobe> lobes = creature_lobes();
  std::vector<Vec3> p(dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    p[i] = (creature_radius(dirs[i], lobes) * dirs[i]).cwiseProduct(scale);
  }
  Triangles t;
  t.reserve(4 * (n[0] * n[1] + n[1] * n[2] + n[2] * n[0]));
  for (std::size_t s = 0; s < sides.size(); ++s) {
    const std::size_t nu = n[side_axes[s][0]];
    const std::size_t nv = n[side_axes[s][1]];
    const std::vector<Index>& side = sides[s];
    for (std::size_t b = 0; b < nv; ++b) {
      for (std::size_t a = 0; a < nu; ++a) {
        const std::size_t q = b * (nu + 1) + a;
        add_quad(p, t, side[q], side[q + 1], side[q + nu + 2], side[q + nu + 1]);
      }
    }
  }
  return Mesh::from_triangles(std::move(p), t);
}

// -- torus ------------------------------------------------------------------------------------

//! Wraps an angle to (-pi, pi].
double wrap(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a, kTwoPi);
  if (a > std::numbers::pi) a -= kTwoPi;
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

struct TorusBump {
  double theta;   //!< angle around z
  double phi;     //!< angle around the tube, 0 on the outer rim
  double height;  //!< added to the tube radius
  double width;   //!< in surface units
};

Mesh bumpy_torus(std::size_t target) {
  constexpr double kMajor = 1.0;
  constexpr double kMinor = 0.32;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // Quads about square: the mean tube circumference is about 0.4 of the centre circle's.
  const auto n_tube = static_cast<std::size_t>(
      std::max(3.0, std::round(std::sqrt(static_cast<double>(target) / (2.0 * 2.5)))));
  const auto n_around = static_cast<std::size_t>(
      std::max(3.0, std::round(static_cast<double>(target) / (2.0 * static_cast<double>(n_tube)))));
  const std::array<TorusBump, 7> bumps = {{{0.4, 1.2, 0.12, 0.22},
                                           {1.5, -0.9, 0.10, 0.25},
                                           {2.3, 2.4, 0.09, 0.20},
                                           {3.3, 0.9, 0.14, 0.26},
                                           {4.2, -2.0, 0.10, 0.22},
                                           {5.0, 1.9, 0.12, 0.24},
                                           {5.8, -0.5, 0.08, 0.18}}};
  std::vector<double> cos_phi(n_tube);
  std::vector<double> sin_phi(n_tube);
  for (std::size_t j = 0; j < n_tube; ++j) {
    const double phi = kTwoPi * static_cast<double>(j) / static_cast<double>(n_tube);
    cos_phi[j] = std::cos(phi);
    sin_phi[j] = std::sin(phi);
  }
  std::vector<Vec3> p;
  p.reserve(n_around * n_tube);
  // Per ring, the bumps within reach of it and their squared distance around: most rings have
  // none, which keeps the inner loop cheap.
  std::vector<std::pair<const TorusBump*, double>> near;
  for (std::size_t i = 0; i < n_around; ++i) {
    const double theta = kTwoPi * static_cast<double>(i) / static_cast<double>(n_around);
    const Vec3 radial(std::cos(theta), std::sin(theta), 0.0);
    near.clear();
    for (const TorusBump& b : bumps) {
      const double ds = kMajor * wrap(theta - b.theta) / b.width;
      if (ds * ds < 9.0) near.emplace_back(&b, ds * ds);
    }
    // The creased rim wanders up and down as it goes around, and the tube swells three times.
    const double crease_phi = 0.35 * std::sin(2.0 * theta);
    const double swell = 1.0 + 0.15 * std::cos(3.0 * theta);
    for (std::size_t j = 0; j < n_tube; ++j) {
      const double phi = kTwoPi * static_cast<double>(j) / static_cast<double>(n_tube);
      const double psi = wrap(phi - crease_phi);
      // Rounded-square cross-section with one sharp corner (the |psi| term) on the rim.
      double rho = kMinor * swell *
                   (1.0 + 0.08 * std::cos(4.0 * psi) + 0.2 * std::exp(-std::abs(psi) / 0.22));
      for (const auto& [b, ds2] : near) {
        const double dt = kMinor * wrap(phi - b->phi) / b->width;
        const double s2 = ds2 + dt * dt;
        if (s2 < 9.0) rho += b->height * (std::exp(-s2) - std::exp(-9.0));
      }
      const Vec3 tube = cos_phi[j] * radial + Vec3(0.0, 0.0, sin_phi[j]);
      rho += 0.01 * fbm((kMajor * radial + kMinor * tube) * 4.0, 3);
      // Each cross-section stays in its own half-plane (rho < kMajor), so no self-intersection.
      p.push_back(kMajor * radial + rho * tube);
    }
  }
  const Triangles t = detail::torus_grid(p, n_around, n_tube);
  return Mesh::from_triangles(std::move(p), t);
}

// -- terrain ----------------------------------------------------------------------------------

//! Planar fractal sum: rolling hills when folded is false; when it is true each octave is folded
//! by (1 - |noise|)², which puts sharp crests along the noise's zero set (ridges).
double fbm2(double x, double y, int octaves, bool folded) {
  double sum = 0.0;
  double amplitude = 1.0;
  for (int o = 0; o < octaves; ++o) {
    const double n = value_noise(x, y);
    const double r = 1.0 - std::abs(n);
    sum += amplitude * (folded ? r * r : n);
    // Double the frequency and turn by about 37° (a 3-4-5 rotation), so the octaves' lattices do
    // not line up into axis-parallel streaks.
    const double rx = 0.8 * x - 0.6 * y;
    const double ry = 0.6 * x + 0.8 * y;
    x = 2.0 * rx + 3.7;
    y = 2.0 * ry - 11.3;
    amplitude *= folded ? 0.4 : 0.5;
  }
  return sum;
}

Mesh terrain(std::size_t target) {
  // A hexagon of side n cut into 6 n² equilateral triangles, mapped radially onto the unit disk
  // (hexagonal rings become circles), which distorts the triangles by at most 1 / cos 30°.
  const auto n = static_cast<std::int64_t>(
      std::max(1.0, std::round(std::sqrt(static_cast<double>(target) / 6.0))));
  const std::int64_t side = 2 * n + 1;
  std::vector<Index> index(static_cast<std::size_t>(side * side), kInvalidIndex);
  const auto slot = [n, side](std::int64_t i, std::int64_t j) {
    return static_cast<std::size_t>((j + n) * side + (i + n));
  };
  const auto inside = [n](std::int64_t i, std::int64_t j) {
    return std::abs(i) <= n && std::abs(j) <= n && std::abs(i + j) <= n;
  };
  // The cliff: a curved fault line across the disk. Across it the surface follows the profile
  // (u - k w tanh(u/w), H (1 + tanh(u/w)) / 2) in the lattice coordinate u, whose arc length per
  // unit u stays within [0.77, 1] when H = 2 w sqrt(1 - (1 - k)²): the vertices crowd together
  // horizontally where the cliff is steep, so its triangles keep their shape.
  constexpr double kCliffK = 0.8;
  constexpr double kCliffW = 0.11;
  const double cliff_h = 2.0 * kCliffW * std::sqrt(1.0 - (1.0 - kCliffK) * (1.0 - kCliffK));
  const Vec3 normal(std::cos(0.6), std::sin(0.6), 0.0);
  const Vec3 tangent(-normal.y(), normal.x(), 0.0);
  std::vector<Vec3> p;
  p.reserve(static_cast<std::size_t>(3 * n * n + 3 * n + 1));
  for (std::int64_t j = -n; j <= n; ++j) {
    for (std::int64_t i = -n; i <= n; ++i) {
      if (!inside(i, j)) continue;
      index[slot(i, j)] = idx(p.size());
      const auto di = static_cast<double>(i);
      const auto dj = static_cast<double>(j);
      Vec3 q(di + 0.5 * dj, dj * std::sqrt(3.0) / 2.0, 0.0);
      const double hex = static_cast<double>(std::max({std::abs(i), std::abs(j), std::abs(i + j)}));
      if (hex > 0.0) q *= hex / (static_cast<double>(n) * q.norm());
      const double along = q.dot(tangent);
      const double u = q.dot(normal) - (0.12 + 0.1 * std::sin(2.5 * along));
      const double tanh_u = std::tanh(u / kCliffW);
      q -= kCliffK * kCliffW * tanh_u * normal;
      double z = 0.5 * cliff_h * (1.0 + tanh_u);
      // Ridges, rolling hills and a general rise towards one side.
      z += 0.1 * fbm2(1.1 * q.x() + 0.9 * q.y() + 0.3, 0.9 * q.x() - 1.1 * q.y() + 0.7, 3, true);
      z += 0.06 * fbm2(1.3 * q.x() + 5.1, 1.3 * q.y() + 2.3, 3, false);
      z += 0.05 * q.dot(Vec3(-0.6, 0.8, 0.0));
      p.emplace_back(q.x(), q.y(), z);
    }
  }
  Triangles t;
  t.reserve(static_cast<std::size_t>(6 * n * n));
  for (std::int64_t j = -n; j < n; ++j) {
    for (std::int64_t i = -n; i < n; ++i) {
      // Lattice vector (1, 0) then (0, 1) is counter-clockwise seen from +z.
      if (inside(i, j) && inside(i + 1, j) && inside(i, j + 1)) {
        t.push_back({index[slot(i, j)], index[slot(i + 1, j)], index[slot(i, j + 1)]});
      }
      if (inside(i + 1, j) && inside(i + 1, j + 1) && inside(i, j + 1)) {
        t.push_back({index[slot(i + 1, j)], index[slot(i + 1, j + 1)], index[slot(i, j + 1)]});
      }
    }
  }
  return Mesh::from_triangles(std::move(p), t);
}

}  // namespace

std::string_view shape_name(Shape shape) {
  switch (shape) {
    case Shape::kCreature:
      return "creature";
    case Shape::kTorus:
      return "torus";
    case Shape::kTerrain:
      return "terrain";
  }
  return "unknown";
}

std::optional<Shape> shape_from_name(std::string_view name) {
  for (Shape s : all_shapes()) {
    if (shape_name(s) == name) return s;
  }
  return std::nullopt;
}

std::vector<Shape> all_shapes() { return {Shape::kCreature, Shape::kTorus, Shape::kTerrain}; }

Mesh make_shape(Shape shape, std::size_t target_triangles) {
  if (target_triangles < kMinTriangles || target_triangles > kMaxTriangles) {
    throw UsageError("shapes::make_shape: target_triangles must be in [1000, 2000000], got " +
                     std::to_string(target_triangles));
  }
  switch (shape) {
    case Shape::kCreature:
      return creature(target_triangles);
    case Shape::kTorus:
      return bumpy_torus(target_triangles);
    case Shape::kTerrain:
      return terrain(target_triangles);
  }
  throw UsageError("shapes::make_shape: unknown shape");
}

}  // namespace rectatlas::shapes
