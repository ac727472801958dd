// The fluid command's jets (fluid_forces.h).

#include "fluid_forces.h"

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rectatlas::cli {
namespace {

using Eigen::Vector3d;

// Defaults of a jet given without them, in D units.
constexpr double kStrength = 8.0, kRadius = 0.07;

Vector3d vertex_position(long long n, std::span<const Vector3d> vertices, const std::string& who) {
  if (n < 0 || static_cast<std::size_t>(n) >= vertices.size())
    throw UsageError(fmt::format("{}: vertex {} does not exist (the input has {} vertices)", who, n,
                                 vertices.size()));
  return vertices[static_cast<std::size_t>(n)];
}

void scale(pde::Jet& j, double diagonal) {
  j.strength *= diagonal;
  j.radius *= diagonal;
}

}  // namespace

pde::Jet parse_jet(const std::string& text, std::span<const Vector3d> vertices, double diagonal) {
  const std::string who = fmt::format("--jet \"{}\"", text);
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
  const bool at_vertex = !parts.empty() && !parts[0].empty() && parts[0][0] == 'v';
  const std::size_t position_fields = at_vertex ? 1 : 3;
  if (parts.size() < position_fields + 3 || parts.size() > position_fields + 8)
    throw UsageError(fmt::format(
        "{}: expected x,y,z (or vN),dx,dy,dz[,strength[,radius[,start[,end[,dye]]]]]", who));
  std::vector<double> v;
  for (std::size_t n = at_vertex ? 1 : 0; n < parts.size(); ++n) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(parts[n], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != parts[n].size() || !std::isfinite(x))
      throw UsageError(fmt::format("{}: \"{}\" is not a number", who, parts[n]));
    v.push_back(x);
  }
  pde::Jet j;
  std::size_t at = 0;
  if (at_vertex) {
    std::size_t used = 0;
    long long n = -1;
    try {
      n = std::stoll(parts[0].substr(1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used + 1 != parts[0].size())
      throw UsageError(fmt::format("{}: \"{}\" is not a vertex (vN)", who, parts[0]));
    j.position = vertex_position(n, vertices, who);
  } else {
    j.position = Vector3d(v[0], v[1], v[2]);
    at = 3;
  }
  j.direction = Vector3d(v[at], v[at + 1], v[at + 2]);
  at += 3;
  j.strength = at < v.size() ? v[at] : kStrength;
  j.radius = at + 1 < v.size() ? v[at + 1] : kRadius;
  j.start = at + 2 < v.size() ? v[at + 2] : 0.0;
  j.end = at + 3 < v.size() ? v[at + 3] : std::numeric_limits<double>::infinity();
  j.dye = at + 4 < v.size() ? static_cast<int>(v[at + 4]) : 0;
  if (!(j.direction.norm() > 0.0)) throw UsageError(fmt::format("{}: the direction is zero", who));
  if (!(j.radius > 0.0)) throw UsageError(fmt::format("{}: the radius must be positive", who));
  if (j.dye < -1 || j.dye >= pde::kMaxDyes)
    throw UsageError(
        fmt::format("{}: dye {} (0 to {}, or -1 for none)", who, j.dye, pde::kMaxDyes - 1));
  scale(j, diagonal);
  return j;
}

FluidForces read_forces(const std::string& path, std::span<const Vector3d> vertices,
                        double diagonal) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(io::read_file_bytes(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "", fmt::format("not JSON ({})", e.what()));
  }
  FluidForces f;
  f.given = true;
  const auto bad = [&](const std::string& what) { return InputError(path, 0, "", what); };
  if (!doc.is_object()) throw bad("expected an object with \"jets\"");
  try {
    f.dyes = doc.value("dyes", 0);
    f.initial_speed = doc.value("initial_speed", 0.0);
    const nlohmann::json jets = doc.value("jets", nlohmann::json::array());
    if (!jets.is_array()) throw bad("\"jets\" must be an array");
    for (std::size_t n = 0; n < jets.size(); ++n) {
      const nlohmann::json& e = jets[n];
      if (!e.is_object()) throw bad(fmt::format("jet {} is not an object", n));
      pde::Jet j;
      if (e.contains("vertex")) {
        const auto v = e.at("vertex").get<long long>();
        if (v < 0 || static_cast<std::size_t>(v) >= vertices.size())
          throw bad(fmt::format("jet {}: vertex {} does not exist (the input has {} vertices)", n,
                                v, vertices.size()));
        j.position = vertices[static_cast<std::size_t>(v)];
      } else {
        const auto p = e.at("position").get<std::vector<double>>();
        if (p.size() != 3) throw bad(fmt::format("jet {}: \"position\" needs 3 numbers", n));
        j.position = Vector3d(p[0], p[1], p[2]);
      }
      const auto d = e.at("direction").get<std::vector<double>>();
      if (d.size() != 3) throw bad(fmt::format("jet {}: \"direction\" needs 3 numbers", n));
      j.direction = Vector3d(d[0], d[1], d[2]);
      j.strength = e.value("strength", kStrength);
      j.radius = e.value("radius", kRadius);
      j.start = e.value("start", 0.0);
      j.end =
          e.contains("end") ? e.at("end").get<double>() : std::numeric_limits<double>::infinity();
      j.dye = e.value("dye", 0);
      j.dye_rate = e.value("dye_rate", 1.0);
      if (!(j.radius > 0.0)) throw bad(fmt::format("jet {}: \"radius\" must be positive", n));
      if (j.dye < -1 || j.dye >= pde::kMaxDyes)
        throw bad(
            fmt::format("jet {}: dye {} (0 to {}, or -1 for none)", n, j.dye, pde::kMaxDyes - 1));
      scale(j, diagonal);
      f.jets.push_back(j);
    }
  } catch (const nlohmann::json::exception& e) {
    throw bad(e.what());
  }
  return f;
}

FluidForces default_forces(std::span<const Vector3d> surface, double diagonal, double run_seconds) {
  FluidForces f;
  Vector3d centre = Vector3d::Zero();
  for (const Vector3d& x : surface) centre += x;
  if (!surface.empty()) centre /= static_cast<double>(surface.size());
  const std::array<Vector3d, 3> out{Vector3d(1.0, 0.6, 0.2).normalized(),
                                    Vector3d(-0.8, 0.3, 0.7).normalized(),
                                    Vector3d(0.1, -0.9, -0.5).normalized()};
  for (int k = 0; k < 3; ++k) {
    // The surface point farthest out along the direction, pushed round the axis through the
    // centre: three swirls that meet and shear.
    Vector3d best = centre;
    double reach = -std::numeric_limits<double>::infinity();
    for (const Vector3d& x : surface)
      if ((x - centre).dot(out[k]) > reach) {
        reach = (x - centre).dot(out[k]);
        best = x;
      }
    pde::Jet j;
    j.position = best;
    const Vector3d& axis = out[(k + 1) % 3];
    j.direction = axis.cross(best - centre);
    if (!(j.direction.norm() > 0.0)) j.direction = out[(k + 2) % 3];
    j.strength = kStrength;
    j.radius = kRadius;
    j.start = 0.1 * run_seconds * k;
    j.end = 0.6 * run_seconds;
    j.dye = k;
    j.dye_rate = 2.0;
    scale(j, diagonal);
    f.jets.push_back(j);
  }
  f.dyes = 3;
  return f;
}

}  // namespace rectatlas::cli
