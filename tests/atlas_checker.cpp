#include "atlas_checker.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace rectatlas::test {

Obj read_obj(const std::string& path) {
  Obj o;
  std::ifstream in(path);
  if (!in) {
    o.problems.push_back("cannot open " + path);
    return o;
  }
  std::string line;
  long group = -1;
  std::set<long> seen;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      std::array<double, 3> p{};
      s >> p[0] >> p[1] >> p[2];
      o.v.push_back(p);
    } else if (tag == "vt") {
      std::array<double, 2> t{};
      s >> t[0] >> t[1];
      o.vt.push_back(t);
    } else if (tag == "g") {
      std::string name;
      s >> name;
      if (name.rfind("chart_", 0) != 0) o.problems.push_back("group '" + name + "' is not chart_k");
      group = std::stol(name.substr(6));
      if (!seen.insert(group).second)
        o.problems.push_back("the faces of " + name + " are not contiguous");
    } else if (tag == "f") {
      std::array<Corner, 3> c{};
      for (int k = 0; k < 3; ++k) {
        std::string w;
        s >> w;
        const auto slash = w.find('/');
        if (slash == std::string::npos) {
          o.problems.push_back("a face corner has no vt: " + line);
          break;
        }
        c[k] = {std::stol(w.substr(0, slash)) - 1, std::stol(w.substr(slash + 1)) - 1};
      }
      std::string extra;
      if (s >> extra) o.problems.push_back("a face is not a triangle: " + line);
      if (group < 0) o.problems.push_back("a face comes before any group");
      o.f.push_back(c);
      o.chart.push_back(group);
    }
  }
  return o;
}

namespace {

double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace

AtlasCheck check_atlas_output(const std::string& dir) {
  AtlasCheck r;
  auto fail = [&](std::string s) {
    if (r.violations.size() < 20) r.violations.push_back(std::move(s));
  };
  const Obj obj = read_obj(dir + "/mesh.obj");
  for (const auto& p : obj.problems) fail(p);
  nlohmann::json j;
  {
    std::ifstream in(dir + "/atlas.json");
    if (!in) {
      fail("cannot open atlas.json");
      return r;
    }
    in >> j;
  }
  if (j.value("format", "") != "rectatlas-atlas" || j.value("version", 0) != 1)
    fail("atlas.json is not rectatlas-atlas version 1");
  // The textures: "textures" [{"width", "height"}, ...] with each chart's "texture" index, or,
  // without them, one texture of width x height. "width" and "height" are the largest sides.
  std::vector<std::array<double, 2>> textures;
  if (j.contains("textures")) {
    double widest = 0.0, tallest = 0.0;
    for (const auto& t : j["textures"]) {
      textures.push_back({t["width"].get<double>(), t["height"].get<double>()});
      widest = std::max(widest, textures.back()[0]);
      tallest = std::max(tallest, textures.back()[1]);
      if (!(textures.back()[0] >= 1.0 && textures.back()[1] >= 1.0))
        fail("texture " + std::to_string(textures.size() - 1) + " is empty");
    }
    if (textures.empty()) fail("atlas.json lists no textures");
    if (widest != j["width"].get<double>() || tallest != j["height"].get<double>())
      fail("atlas.json's width x height is not its largest texture sides");
  } else {
    textures.push_back({j["width"].get<double>(), j["height"].get<double>()});
  }
  // A rotated chart's sample (i, j) is pixel (x + h - j, y + i); its block is (h+1) x (w+1).
  struct Rect {
    long x, y, w, h, faces;
    bool rotated;
    std::size_t texture;
    double W, H;  // its texture's size
    long bw() const { return rotated ? h + 1 : w + 1; }
    long bh() const { return rotated ? w + 1 : h + 1; }
  };
  std::vector<Rect> rect;
  for (const auto& c : j["charts"]) {
    if (c["id"].get<std::size_t>() != rect.size()) fail("chart ids are not 0, 1, 2, ...");
    const std::size_t t = c.value("texture", std::size_t{0});
    if (t >= textures.size()) {
      fail("chart " + std::to_string(rect.size()) + " is on a texture atlas.json does not list");
      return r;
    }
    rect.push_back({c["x"].get<long>(), c["y"].get<long>(), c["w"].get<long>(), c["h"].get<long>(),
                    c["faces"].get<long>(), c.value("rotated", false), t, textures[t][0],
                    textures[t][1]});
  }
  r.charts = rect.size();
  r.faces = obj.f.size();

  // Invariant 4 (per texture) and PE = sum of w h over the textures' total area.
  double used = 0.0, total = 0.0;
  for (const auto& t : textures) total += t[0] * t[1];
  for (std::size_t a = 0; a < rect.size(); ++a) {
    const Rect& p = rect[a];
    if (p.w < 1 || p.h < 1) fail("chart " + std::to_string(a) + " has an empty side");
    if (p.x < 0 || p.y < 0 || p.x + p.bw() > p.W || p.y + p.bh() > p.H)
      fail("chart " + std::to_string(a) + "'s sample block leaves its texture");
    for (std::size_t b = a + 1; b < rect.size(); ++b) {
      const Rect& q = rect[b];
      if (p.texture == q.texture && p.x < q.x + q.bw() && q.x < p.x + p.bw() &&
          p.y < q.y + q.bh() && q.y < p.y + p.bh())
        fail("the sample blocks of charts " + std::to_string(a) + " and " + std::to_string(b) +
             " overlap");
    }
    used += static_cast<double>(p.w) * static_cast<double>(p.h);
  }
  r.packing_efficiency = used / total;

  // Texel coordinates (i, j) of every texture index in the chart that uses it. No two charts
  // share a vt (one vt per chart at a border vertex: docs/architecture.md, "Output contract"),
  // not even with one texture per chart, where the same UV value can stand for texels of two
  // textures.
  std::vector<long> vt_chart(obj.vt.size(), -1);
  // Per vt: a vt in two charts fails above, so one texel each is enough.
  std::vector<std::array<double, 2>> texels(obj.vt.size(), {0.0, 0.0});
  const auto texel = [&](long, long t) { return texels[static_cast<std::size_t>(t)]; };
  std::vector<long> count(rect.size(), 0);
  for (std::size_t f = 0; f < obj.f.size(); ++f) {
    const long k = obj.chart[f];
    if (k < 0 || static_cast<std::size_t>(k) >= rect.size()) {
      fail("face " + std::to_string(f) + " is in an unknown chart");
      return r;
    }
    ++count[k];
    for (const Corner& c : obj.f[f]) {
      if (c.v < 0 || c.v >= static_cast<long>(obj.v.size()) || c.t < 0 ||
          c.t >= static_cast<long>(obj.vt.size())) {
        fail("face " + std::to_string(f) + " has an index out of range");
        return r;
      }
      if (vt_chart[c.t] >= 0 && vt_chart[c.t] != k)
        fail("vt " + std::to_string(c.t + 1) + " is used by two charts");
      vt_chart[c.t] = k;
      const double dx = obj.vt[c.t][0] * rect[k].W - 0.5 - rect[k].x;
      const double dy = obj.vt[c.t][1] * rect[k].H - 0.5 - rect[k].y;
      texels[static_cast<std::size_t>(c.t)] = rect[k].rotated
                                                  ? std::array<double, 2>{dy, rect[k].h - dx}
                                                  : std::array<double, 2>{dx, dy};
    }
  }
  for (std::size_t k = 0; k < rect.size(); ++k)
    if (count[k] != rect[k].faces)
      fail("chart " + std::to_string(k) + " has " + std::to_string(count[k]) +
           " faces in mesh.obj but atlas.json says " + std::to_string(rect[k].faces));

  // Invariant 2 (faces), and SE of invariant 5 recomputed with the formula of docs/architecture.md.
  double sum_l2 = 0.0, sum_a3 = 0.0, sum_uv = 0.0;
  for (std::size_t f = 0; f < obj.f.size(); ++f) {
    const Rect& p = rect[obj.chart[f]];
    const double tol = 1e-6 * std::max(p.w, p.h);
    std::array<std::array<double, 2>, 3> q{};
    std::array<std::array<double, 3>, 3> x{};
    for (int k = 0; k < 3; ++k) {
      q[k] = texel(obj.chart[f], obj.f[f][k].t);
      x[k] = obj.v[obj.f[f][k].v];
      if (q[k][0] < -tol || q[k][0] > p.w + tol || q[k][1] < -tol || q[k][1] > p.h + tol)
        fail("face " + std::to_string(f) + " leaves its chart's rectangle");
    }
    const double A =
        0.5 * cross2(q[1][0] - q[0][0], q[1][1] - q[0][1], q[2][0] - q[0][0], q[2][1] - q[0][1]);
    if (!(A > 0.0)) {
      fail("face " + std::to_string(f) + " has UV area " + std::to_string(A));
      continue;
    }
    std::array<double, 3> ss{}, st{};
    for (int i = 0; i < 3; ++i) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
      for (int d = 0; d < 3; ++d) {
        ss[d] += x[i][d] * (q[i1][1] - q[i2][1]) / (2 * A);
        st[d] += x[i][d] * (q[i2][0] - q[i1][0]) / (2 * A);
      }
    }
    const double a = ss[0] * ss[0] + ss[1] * ss[1] + ss[2] * ss[2];
    const double c = st[0] * st[0] + st[1] * st[1] + st[2] * st[2];
    const std::array<double, 3> e1{x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]};
    const std::array<double, 3> e2{x[2][0] - x[0][0], x[2][1] - x[0][1], x[2][2] - x[0][2]};
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                 cz = e1[0] * e2[1] - e1[1] * e2[0];
    const double a3 = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    sum_l2 += (a + c) / 2 * a3;
    sum_a3 += a3;
    sum_uv += A;
  }
  // Scaling UV by k = sqrt(ΣA3/ΣA) divides each L2² by k².
  r.stretch_efficiency = sum_a3 > 0 ? 1.0 / (sum_l2 / sum_a3 * sum_uv / sum_a3) : 0.0;

  // Invariant 1: each chart's cut surface (corners joined where both v and vt agree) is a disk.
  std::vector<std::map<std::pair<Corner, Corner>, int>> edges(rect.size());
  std::vector<std::set<Corner>> nodes(rect.size());
  for (std::size_t f = 0; f < obj.f.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      Corner a = obj.f[f][k], b = obj.f[f][(k + 1) % 3];
      nodes[obj.chart[f]].insert(a);
      if (b < a) std::swap(a, b);
      ++edges[obj.chart[f]][{a, b}];
    }
  // Boundary edges of every chart by mesh edge, for invariant 3.
  std::map<std::pair<long, long>, std::vector<std::pair<long, std::pair<Corner, Corner>>>> border;
  for (std::size_t k = 0; k < rect.size(); ++k) {
    long boundary = 0;
    std::map<Corner, int> degree;
    for (const auto& [e, n] : edges[k]) {
      if (n > 2) fail("chart " + std::to_string(k) + " has an edge in more than two faces");
      if (n == 1) {
        ++boundary;
        ++degree[e.first];
        ++degree[e.second];
        const long u = std::min(e.first.v, e.second.v), v = std::max(e.first.v, e.second.v);
        border[{u, v}].push_back({static_cast<long>(k), e});
      }
    }
    const long chi =
        static_cast<long>(nodes[k].size()) - static_cast<long>(edges[k].size()) + count[k];
    if (chi != 1)
      fail("chart " + std::to_string(k) + " has Euler characteristic " + std::to_string(chi));
    for (const auto& [c, d] : degree)
      if (d != 2) fail("chart " + std::to_string(k) + "'s boundary is not one simple loop");
    if (boundary < 3)
      fail("chart " + std::to_string(k) + " has a boundary of " + std::to_string(boundary) +
           " edges");
    // Invariant 2 (boundary): every boundary node on a side, and the four corners are nodes.
    const Rect& p = rect[k];
    const double tol = 1e-6 * std::max(p.w, p.h);
    int corners = 0;
    for (const auto& [c, d] : degree) {
      const auto t = texel(static_cast<long>(k), c.t);
      const bool on_x = std::abs(t[0]) <= tol || std::abs(t[0] - p.w) <= tol;
      const bool on_y = std::abs(t[1]) <= tol || std::abs(t[1] - p.h) <= tol;
      if (!on_x && !on_y)
        fail("chart " + std::to_string(k) + " has a boundary vertex off its rectangle");
      corners += on_x && on_y ? 1 : 0;
    }
    if (corners != 4)
      fail("chart " + std::to_string(k) + " has " + std::to_string(corners) + " corner vertices");
  }

  // Invariant 3: the two sides of every border edge at mirrored texel offsets along their sides,
  // offset_a + offset_b the same integer at both ends.
  const auto side_offsets = [&](long k, const Corner& a, const Corner& b, double& oa, double& ob) {
    const Rect& p = rect[k];
    const double tol = 1e-6 * std::max(p.w, p.h);
    const auto ta = texel(k, a.t);
    const auto tb = texel(k, b.t);
    const double w = static_cast<double>(p.w), h = static_cast<double>(p.h);
    if (std::abs(ta[1]) <= tol && std::abs(tb[1]) <= tol) {
      oa = ta[0];
      ob = tb[0];
      return true;
    }
    if (std::abs(ta[0] - w) <= tol && std::abs(tb[0] - w) <= tol) {
      oa = w + ta[1];
      ob = w + tb[1];
      return true;
    }
    if (std::abs(ta[1] - h) <= tol && std::abs(tb[1] - h) <= tol) {
      oa = w + h + w - ta[0];
      ob = w + h + w - tb[0];
      return true;
    }
    if (std::abs(ta[0]) <= tol && std::abs(tb[0]) <= tol) {
      oa = 2 * w + h + h - ta[1];
      ob = 2 * w + h + h - tb[1];
      return true;
    }
    return false;
  };
  for (const auto& [edge, sides] : border) {
    if (sides.size() == 1) continue;  // on the mesh boundary
    if (sides.size() != 2) {
      fail("mesh edge " + std::to_string(edge.first + 1) + "-" + std::to_string(edge.second + 1) +
           " is on " + std::to_string(sides.size()) + " chart boundaries");
      continue;
    }
    double o[2][2];
    bool ok = true;
    for (int s = 0; s < 2; ++s) {
      const auto& [k, e] = sides[s];
      // Order both sides' ends by mesh vertex so the sums pair the same points.
      const Corner a = e.first.v == edge.first ? e.first : e.second;
      const Corner b = e.first.v == edge.first ? e.second : e.first;
      if (!side_offsets(k, a, b, o[s][0], o[s][1])) {
        fail("a border edge of chart " + std::to_string(k) + " is not along one side");
        ok = false;
      }
    }
    if (!ok) continue;
    const double s0 = o[0][0] + o[1][0], s1 = o[0][1] + o[1][1];
    const auto perimeter = [&](long k) { return 2.0 * static_cast<double>(rect[k].w + rect[k].h); };
    double d = std::abs(s0 - s1);
    for (double p : {perimeter(sides[0].first), perimeter(sides[1].first)})
      d = std::min(d, std::abs(d - p));
    if (d > 1e-6 || std::abs(s0 - std::round(s0)) > 1e-6)
      fail("border edge " + std::to_string(edge.first + 1) + "-" + std::to_string(edge.second + 1) +
           " between charts " + std::to_string(sides[0].first) + " and " +
           std::to_string(sides[1].first) + " is not texel-matched");
    ++r.border_edges;
  }

  // The border table ("borders"): runs tile each side, and every chart-boundary edge of mesh.obj
  // lies in a run of its chart that names the chart on its other side and maps both its ends
  // onto that chart's texel coordinates of the same vertices.
  struct Run {
    int side;
    double begin, texels, neighbour_begin;
    long neighbour;  // -1 on the mesh boundary
    int neighbour_side;
    bool reversed;
  };
  const auto side_index = [](const std::string& s) {
    return s == "bottom" ? 0 : s == "right" ? 1 : s == "top" ? 2 : s == "left" ? 3 : -1;
  };
  std::vector<std::vector<Run>> runs(rect.size());
  if (!j.contains("borders") || j["borders"].size() != rect.size()) {
    fail("atlas.json has no border table of one list per chart");
  } else {
    for (std::size_t k = 0; k < rect.size(); ++k) {
      double next[4] = {0, 0, 0, 0};
      for (const auto& x : j["borders"][k]) {
        Run run{side_index(x["side"].get<std::string>()),
                x["begin"].get<double>(),
                x["texels"].get<double>(),
                0.0,
                -1,
                -1,
                false};
        if (!x["neighbour"].is_null()) {
          run.neighbour = x["neighbour"].get<long>();
          run.neighbour_side = side_index(x["neighbour_side"].get<std::string>());
          run.neighbour_begin = x["neighbour_begin"].get<double>();
          run.reversed = x["reversed"].get<bool>();
        }
        if (run.side < 0 || run.begin != next[run.side])
          fail("chart " + std::to_string(k) + "'s border runs do not tile its sides");
        else
          next[run.side] = run.begin + run.texels;
        runs[k].push_back(run);
      }
      const double w = static_cast<double>(rect[k].w), h = static_cast<double>(rect[k].h);
      if (next[0] != w || next[1] != h || next[2] != w || next[3] != h)
        fail("chart " + std::to_string(k) + "'s border runs do not cover its sides");
    }
    // Position along side s of chart k of texel point t, or NaN when t is not on that side.
    const auto along = [&](long k, int side, const std::array<double, 2>& t) {
      const double tol = 1e-6 * std::max(rect[k].w, rect[k].h);
      const double w = static_cast<double>(rect[k].w), h = static_cast<double>(rect[k].h);
      const double fixed[4] = {t[1], t[0] - w, t[1] - h, t[0]};
      if (std::abs(fixed[side]) > tol) return std::nan("");
      return side == 0 || side == 2 ? t[0] : t[1];
    };
    std::size_t mismatches = 0;
    for (const auto& [edge, sides] : border) {
      for (std::size_t s = 0; s < sides.size() && s < 2; ++s) {
        const auto& [k, e] = sides[s];
        const Corner a = e.first.v == edge.first ? e.first : e.second;
        const Corner b = e.first.v == edge.first ? e.second : e.first;
        const Run* hit = nullptr;
        double pa = 0.0, pb = 0.0;
        for (const Run& run : runs[k]) {
          pa = along(k, run.side, texel(k, a.t));
          pb = along(k, run.side, texel(k, b.t));
          const double mid = 0.5 * (pa + pb);
          if (mid > run.begin && mid < run.begin + run.texels) {
            hit = &run;
            break;
          }
        }
        bool ok = hit != nullptr;
        if (ok && sides.size() == 1) ok = hit->neighbour < 0;
        if (ok && sides.size() == 2) {
          const auto& [ko, eo] = sides[1 - s];
          const Corner ao = eo.first.v == edge.first ? eo.first : eo.second;
          const Corner bo = eo.first.v == edge.first ? eo.second : eo.first;
          const auto map = [&](double p) {
            const double d = p - hit->begin;
            return hit->neighbour_begin + (hit->reversed ? hit->texels - d : d);
          };
          ok = hit->neighbour == ko && hit->neighbour_side >= 0 &&
               std::abs(map(pa) - along(ko, hit->neighbour_side, texel(ko, ao.t))) <= 1e-6 &&
               std::abs(map(pb) - along(ko, hit->neighbour_side, texel(ko, bo.t))) <= 1e-6;
        }
        if (!ok && ++mismatches <= 3)
          fail("border edge " + std::to_string(edge.first + 1) + "-" +
               std::to_string(edge.second + 1) + " of chart " + std::to_string(k) +
               " is not where atlas.json's border table puts it");
      }
    }
  }

  // Invariant 5: the reported metrics agree with the files.
  const auto& m = j["metrics"];
  if (std::abs(m["stretch_efficiency"].get<double>() - r.stretch_efficiency) >
      1e-6 * r.stretch_efficiency + 1e-9)
    fail("atlas.json's SE " + std::to_string(m["stretch_efficiency"].get<double>()) +
         " is not the recomputed " + std::to_string(r.stretch_efficiency));
  if (std::abs(m["packing_efficiency"].get<double>() - r.packing_efficiency) > 1e-9)
    fail("atlas.json's PE is not Σ w·h / Σ texture areas");
  if (std::abs(m["texture_efficiency"].get<double>() -
               r.stretch_efficiency * r.packing_efficiency) > 1e-6)
    fail("atlas.json's TE is not SE · PE");
  return r;
}

}  // namespace rectatlas::test
