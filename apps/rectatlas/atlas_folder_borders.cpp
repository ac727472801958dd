#include "atlas_folder_borders.h"

#include <rectatlas/chart/border_table.h>
#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "atlas_folder_mesh.h"

namespace rectatlas::cli {
namespace {

using Eigen::Vector2d;

constexpr const char* kCornerNames[4] = {"lower-left", "lower-right", "upper-right", "upper-left"};

// A stretch of a chart's border between two consecutive segment ends, counter-clockwise.
struct Piece {
  std::vector<Halfedge> halfedges;
  std::int64_t offset = 0;  // from the lower-left corner, counter-clockwise
  std::int64_t texels = 0;
  chart::Side side = chart::Side::kBottom;
  std::int64_t begin = 0;  // along the side's axis, as chart::BorderRun::begin
  Index neighbour = kInvalidIndex;
};

class Rebuild {
 public:
  Rebuild(const Mesh& mesh, const cluster::Clustering& c,
          std::vector<std::array<Vector2d, 3>>& texels, const AtlasJson& atlas,
          const FolderFiles& files)
      : mesh_(mesh), c_(c), texels_(texels), atlas_(atlas), files_(files) {}

  FolderBorders run();

 private:
  [[noreturn]] void fail_obj(Index k, const std::string& what) const {
    throw InputError(files_.obj, 0, fmt::format("chart {}", k), what);
  }
  [[noreturn]] void fail_json(const std::string& where, const std::string& what) const {
    throw InputError(files_.json, 0, where, what);
  }
  double width(Index k) const { return static_cast<double>(atlas_.charts[k].width); }
  double height(Index k) const { return static_cast<double>(atlas_.charts[k].height); }
  // The texel coordinates, in h's chart, of h's start.
  Vector2d& uv_from(Halfedge h) const {
    const Face f = mesh_.face(h);
    return texels_[f.idx()][static_cast<std::size_t>(mesh_.corner_index(f, mesh_.from_vertex(h)))];
  }
  std::vector<Halfedge> loop_halfedges(const chart::Borders& b, Index k) const;
  std::size_t find_corner(const std::vector<Halfedge>& loop, Index k, int q) const;
  void snap(Index k, const std::vector<Halfedge>& loop, const std::vector<std::uint8_t>& end);
  std::int64_t offset_of(Halfedge h, Index k) const;
  std::vector<Piece> pieces(Index k, const std::vector<Halfedge>& loop, std::size_t start,
                            const std::vector<std::uint8_t>& end) const;
  const chart::BorderRun& json_run(Index k, const Piece& p) const;

  const Mesh& mesh_;
  const cluster::Clustering& c_;
  std::vector<std::array<Vector2d, 3>>& texels_;
  const AtlasJson& atlas_;
  const FolderFiles& files_;
};

// Chart k's boundary half-edges counter-clockwise, from its loop of segments.
std::vector<Halfedge> Rebuild::loop_halfedges(const chart::Borders& b, Index k) const {
  std::vector<Halfedge> out;
  for (const chart::LoopStep& st : b.loops[k]) {
    const std::vector<Halfedge>& hs = b.segments[st.segment].halfedges;
    if (!st.reversed) {
      out.insert(out.end(), hs.begin(), hs.end());
    } else {
      for (auto it = hs.rbegin(); it != hs.rend(); ++it) out.push_back(mesh_.opposite(*it));
    }
  }
  return out;
}

// The position in the loop of the half-edge starting at corner q of chart k's rectangle.
std::size_t Rebuild::find_corner(const std::vector<Halfedge>& loop, Index k, int q) const {
  const Vector2d want[4] = {{0.0, 0.0}, {width(k), 0.0}, {width(k), height(k)}, {0.0, height(k)}};
  const double tol = texel_tolerance(atlas_, k);
  for (std::size_t i = 0; i < loop.size(); ++i)
    if ((uv_from(loop[i]) - want[q]).lpNorm<Eigen::Infinity>() <= tol) return i;
  fail_obj(k, fmt::format("no vertex of its border is at its rectangle's {} corner ({}, {})",
                          kCornerNames[q], want[q].x(), want[q].y()));
}

// Puts the border vertices of chart k back where they were written: on the rectangle's sides,
// and segment ends on whole texels. A pure function of the coordinates, so every face around a
// vertex keeps the same value.
void Rebuild::snap(Index k, const std::vector<Halfedge>& loop,
                   const std::vector<std::uint8_t>& end) {
  const double tol = texel_tolerance(atlas_, k);
  const auto to = [&](double& x, double side, bool whole) {
    if (std::abs(x) <= tol) {
      x = 0.0;
    } else if (std::abs(x - side) <= tol) {
      x = side;
    } else if (whole && std::abs(x - std::round(x)) <= tol) {
      x = std::round(x);
    }
  };
  std::vector<std::uint8_t> on_border(mesh_.num_vertices(), 0);
  for (Halfedge h : loop) on_border[mesh_.from_vertex(h).idx()] = 1;
  for (Face f : c_.clusters[k].faces) {
    const auto vs = mesh_.vertices(f);
    for (std::size_t i = 0; i < 3; ++i) {
      if (on_border[vs[i].idx()] == 0) continue;
      const bool whole = end[vs[i].idx()] != 0;
      to(texels_[f.idx()][i].x(), width(k), whole);
      to(texels_[f.idx()][i].y(), height(k), whole);
    }
  }
}

// The texel offset, counter-clockwise from the lower-left corner, of a segment end.
std::int64_t Rebuild::offset_of(Halfedge h, Index k) const {
  const Vector2d u = uv_from(h);
  const double w = width(k), ht = height(k);
  double t = -1.0;
  if (u.y() == 0.0 && u.x() >= 0.0 && u.x() < w)
    t = u.x();
  else if (u.x() == w && u.y() >= 0.0 && u.y() < ht)
    t = w + u.y();
  else if (u.y() == ht && u.x() > 0.0 && u.x() <= w)
    t = w + ht + (w - u.x());
  else if (u.x() == 0.0 && u.y() > 0.0 && u.y() <= ht)
    t = 2.0 * w + ht + (ht - u.y());
  if (t < 0.0 || t != std::round(t))
    fail_obj(k, fmt::format("vertex {} ends a border segment at texel ({:.9g}, {:.9g}), not at a "
                            "whole texel of its rectangle's sides",
                            mesh_.from_vertex(h).idx(), u.x(), u.y()));
  return static_cast<std::int64_t>(t);
}

// Chart k's border cut at the segment ends, from the lower-left corner at loop[start].
std::vector<Piece> Rebuild::pieces(Index k, const std::vector<Halfedge>& loop, std::size_t start,
                                   const std::vector<std::uint8_t>& end) const {
  const std::int64_t w = atlas_.charts[k].width, h = atlas_.charts[k].height;
  const std::int64_t perimeter = 2 * (w + h);
  std::vector<Piece> out;
  for (std::size_t n = 0; n < loop.size(); ++n) {
    const Halfedge x = loop[(start + n) % loop.size()];
    if (n == 0 || end[mesh_.from_vertex(x).idx()] != 0) {
      Piece p;
      p.offset = n == 0 ? 0 : offset_of(x, k);
      if (!out.empty() && p.offset <= out.back().offset)
        fail_obj(k, fmt::format("its border does not go round its rectangle counter-clockwise: "
                                "vertex {} is at texel {} of it, after texel {}",
                                mesh_.from_vertex(x).idx(), p.offset, out.back().offset));
      const Face across = mesh_.face(mesh_.opposite(x));
      p.neighbour = across.is_valid() ? c_.face_cluster[across.idx()] : kInvalidIndex;
      out.push_back(std::move(p));
    }
    out.back().halfedges.push_back(x);
  }
  // As chart::border_table() places a step on its side.
  const std::int64_t starts[4] = {0, w, w + h, 2 * w + h};
  const std::int64_t lengths[4] = {w, h, w, h};
  for (std::size_t i = 0; i < out.size(); ++i) {
    Piece& p = out[i];
    p.texels = (i + 1 < out.size() ? out[i + 1].offset : perimeter) - p.offset;
    int s = 0;
    while (s < 4 && (p.offset < starts[s] || p.offset + p.texels > starts[s] + lengths[s])) ++s;
    if (s == 4)
      fail_obj(k, fmt::format("its border from texel {} to {} passes a corner of its rectangle",
                              p.offset, p.offset + p.texels));
    p.side = static_cast<chart::Side>(s);
    p.begin = s < 2 ? p.offset - starts[s] : lengths[s] - (p.offset - starts[s]) - p.texels;
  }
  return out;
}

// atlas.json's run of chart k where mesh.obj has piece p, checked against it.
const chart::BorderRun& Rebuild::json_run(Index k, const Piece& p) const {
  const std::string where = fmt::format("chart {}", k);
  const std::string piece =
      fmt::format("{} {}..{}", chart::side_name(p.side), p.begin, p.begin + p.texels);
  for (const chart::BorderRun& r : atlas_.borders[k]) {
    if (r.side != p.side || r.begin != p.begin) continue;
    if (r.texels != p.texels)
      fail_json(where, fmt::format("\"borders\" has the run {} where mesh.obj's border runs {}",
                                   describe_run(r), piece));
    if (r.neighbour != p.neighbour)
      fail_json(
          where,
          fmt::format("\"borders\" has the run {}, but mesh.obj has {} across it", describe_run(r),
                      p.neighbour == kInvalidIndex ? std::string("the mesh boundary")
                                                   : fmt::format("chart {}", p.neighbour)));
    return r;
  }
  fail_json(where, fmt::format("\"borders\" has no run {}, which mesh.obj's border has", piece));
}

FolderBorders Rebuild::run() {
  chart::Borders found;
  try {
    found = chart::find_borders(mesh_, c_);
  } catch (const MethodError& e) {
    throw InputError(files_.obj, 0, "",
                     fmt::format("{} (the faces of a g chart_k must make a disk)", e.what()));
  }
  const std::size_t n = atlas_.charts.size();
  std::vector<std::vector<Halfedge>> loops(n);
  std::vector<std::array<std::size_t, 4>> corner_at(n);
  // Segment ends: where the chart across changes, and every chart's corners (§5.2 splits the
  // segments there, in the chart across too).
  std::vector<std::uint8_t> end = found.fixed;
  for (Index k = 0; k < n; ++k) {
    loops[k] = loop_halfedges(found, k);
    for (int q = 0; q < 4; ++q) {
      corner_at[k][q] = find_corner(loops[k], k, q);
      end[mesh_.from_vertex(loops[k][corner_at[k][q]]).idx()] = 1;
    }
  }
  for (Index k = 0; k < n; ++k) snap(k, loops[k], end);

  FolderBorders out;
  chart::Borders& b = out.borders;
  const std::size_t segments = atlas_.segments.size();
  b.segments.resize(segments);
  b.loops.resize(n);
  b.fixed = end;
  // Per segment, its piece walked as stored (in the chart "segments" names first) and the other.
  std::vector<std::optional<Piece>> forward(segments), backward(segments);
  out.rectangles.resize(n);
  for (Index k = 0; k < n; ++k) {
    const std::vector<Piece> ps = pieces(k, loops[k], corner_at[k][0], end);
    chart::ChartRectangle& r = out.rectangles[k];
    r.width = atlas_.charts[k].width;
    r.height = atlas_.charts[k].height;
    const std::int64_t corner_offsets[4] = {0, r.width, r.width + r.height, 2 * r.width + r.height};
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Piece& p = ps[i];
      for (int q = 0; q < 4; ++q)
        if (p.offset == corner_offsets[q]) {
          r.corner_step[q] = i;
          r.corners[q] = mesh_.from_vertex(p.halfedges.front());
        }
      const chart::BorderRun& run = json_run(k, p);
      const JsonSegment& js = atlas_.segments[run.segment];
      const bool first = js.chart == k && !forward[run.segment];
      if (!first && (js.other_chart != k || backward[run.segment]))
        fail_json(
            fmt::format("chart {}", k),
            fmt::format("\"borders\" has the run {} of segment {}, which \"segments\" puts "
                        "between chart {} and {}",
                        describe_run(run), run.segment, js.chart,
                        js.other_chart == kInvalidIndex ? std::string("the mesh boundary")
                                                        : fmt::format("chart {}", js.other_chart)));
      (first ? forward : backward)[run.segment] = p;
      b.loops[k].push_back({run.segment, !first});
    }
  }

  for (Index s = 0; s < segments; ++s) {
    const JsonSegment& js = atlas_.segments[s];
    const std::string where = fmt::format("segment {}", s);
    if (!forward[s] || (js.other_chart != kInvalidIndex && !backward[s]))
      fail_json(where, fmt::format("is not on the border of chart {} in mesh.obj",
                                   forward[s] ? js.other_chart : js.chart));
    const Piece& p = *forward[s];
    if (p.neighbour != js.other_chart)
      fail_json(where,
                fmt::format("\"other_chart\" is {}, but mesh.obj has {} across it",
                            js.other_chart == kInvalidIndex ? std::string("null")
                                                            : std::to_string(js.other_chart),
                            p.neighbour == kInvalidIndex ? std::string("the mesh boundary")
                                                         : fmt::format("chart {}", p.neighbour)));
    if (p.texels != js.texels)
      fail_json(where, fmt::format("\"texels\" is {}, but it spans {} texels in mesh.obj",
                                   js.texels, p.texels));
    if (p.halfedges.size() != js.edges)
      fail_json(where, fmt::format("\"edges\" is {}, but it has {} edges in mesh.obj", js.edges,
                                   p.halfedges.size()));
    if (backward[s]) {
      const std::vector<Halfedge>& o = backward[s]->halfedges;
      bool same = o.size() == p.halfedges.size();
      for (std::size_t i = 0; same && i < o.size(); ++i)
        same = o[i] == mesh_.opposite(p.halfedges[o.size() - 1 - i]);
      if (!same)
        throw InputError(files_.obj, 0, where,
                         fmt::format("its sides in chart {} and chart {} are not the same edges",
                                     js.chart, js.other_chart));
    }
    chart::Segment& sg = b.segments[s];
    sg.halfedges = p.halfedges;
    sg.chart = js.chart;
    sg.other_chart = js.other_chart;
    sg.start = mesh_.from_vertex(p.halfedges.front());
    sg.end = mesh_.to_vertex(p.halfedges.back());
    sg.texels = p.texels;
    for (Halfedge h : p.halfedges)
      sg.length +=
          (mesh_.position(mesh_.to_vertex(h)) - mesh_.position(mesh_.from_vertex(h))).norm();
  }
  return out;
}

}  // namespace

FolderBorders rebuild_borders(const Mesh& mesh, const cluster::Clustering& clustering,
                              std::vector<std::array<Eigen::Vector2d, 3>>& texels,
                              const AtlasJson& atlas, const FolderFiles& files) {
  return Rebuild(mesh, clustering, texels, atlas, files).run();
}

}  // namespace rectatlas::cli
