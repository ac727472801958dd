// The quad mesh of a multi-chart geometry image (§7 "Quad Meshes"): samples become vertices,
// texel cells quads, and the cells around an interior extraordinary sample the paper's n-gon.

#include <rectatlas/mesh/error.h>
#include <rectatlas/pde/quad_mesh.h>

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <span>
#include <unordered_map>

namespace rectatlas::pde {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Faces in surface sample ids, with the chart and texel of each corner.
struct Faces {
  std::vector<std::uint32_t> start{0};
  std::vector<std::uint32_t> corners;
  std::vector<std::array<std::int32_t, 2>> texel;
  std::vector<Index> chart;

  std::size_t size() const { return start.size() - 1; }
};

// Every coarse cell of every chart: its corners and every kept sample along its sides, counter-
// clockwise in the texel frame (the charts are positively oriented, so outward on the surface).
Faces cell_faces(const TexelTopology& t, std::span<const int> stride,
                 const std::vector<std::uint8_t>& kept) {
  Faces faces;
  for (std::size_t c = 0; c < t.num_charts(); ++c) {
    const auto k = static_cast<Index>(c);
    const std::int64_t w = t.rectangles[k].width, h = t.rectangles[k].height, s = stride[k];
    const auto visit = [&](std::int64_t i, std::int64_t j) {
      const auto id = static_cast<std::uint32_t>(t.sample_of_local[t.local(k, i, j)]);
      if (kept[id] == 0) return;
      faces.corners.push_back(id);
      faces.texel.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
    };
    for (std::int64_t j0 = 0; j0 < h; j0 += s)
      for (std::int64_t i0 = 0; i0 < w; i0 += s) {
        const std::int64_t i1 = i0 + s, j1 = j0 + s;
        for (std::int64_t i = i0; i < i1; ++i) visit(i, j0);
        for (std::int64_t j = j0; j < j1; ++j) visit(i1, j);
        for (std::int64_t i = i1; i > i0; --i) visit(i, j1);
        for (std::int64_t j = j1; j > j0; --j) visit(i0, j);
        // A chart corner whose two sides are glued to each other (a cone of one quadrant, on
        // coarse atlases) folds its cell onto itself: no polygon mesh has that cell.
        const auto cell = std::span(faces.corners).subspan(faces.start.back());
        for (std::size_t a = 0; a < cell.size(); ++a)
          for (std::size_t b = a + 1; b < cell.size(); ++b)
            if (cell[a] == cell[b])
              throw MethodError(fmt::format(
                  "quad mesh: chart {}'s cell ({}, {}) holds surface sample {} twice (a corner "
                  "whose two sides are glued: a cone of one quadrant; a higher resolution may "
                  "avoid it)",
                  k, i0, j0, cell[a]));
        faces.start.push_back(static_cast<std::uint32_t>(faces.corners.size()));
        faces.chart.push_back(k);
      }
  }
  return faces;
}

// The faces around `centre` made one polygon through the samples around it, or nothing where
// that polygon would not be simple. Each face holds the
// centre once; face f's path runs from the sample after the centre to the one before it, and
// the next face around is the one whose path starts where f's ends.
std::vector<std::uint32_t> merge_around(std::uint32_t centre, std::span<const std::size_t> around,
                                        const std::vector<std::vector<std::uint32_t>>& polygon) {
  std::unordered_map<std::uint32_t, std::size_t> path_from;
  std::vector<std::vector<std::uint32_t>> paths;
  for (const std::size_t f : around) {
    const auto& p = polygon[f];
    const auto at = std::find(p.begin(), p.end(), centre);
    if (std::count(p.begin(), p.end(), centre) != 1)
      throw MethodError(fmt::format(
          "quad mesh: the cells around surface sample {} hold it twice (a cone of one quadrant)",
          centre));
    std::vector<std::uint32_t> path;
    const std::size_t n = p.size(), c = static_cast<std::size_t>(at - p.begin());
    for (std::size_t s = 1; s < n; ++s) path.push_back(p[(c + s) % n]);
    if (!path_from.emplace(path.front(), paths.size()).second)
      throw MethodError(
          fmt::format("quad mesh: the cells around surface sample {} do not form one "
                      "fan",
                      centre));
    paths.push_back(std::move(path));
  }
  std::vector<std::uint32_t> merged;
  std::size_t at = 0;
  // Charts one texel wide can pinch the ring (a sample on two of the cells that are not next to
  // each other around V): no simple polygon then, and V keeps its vertex.
  for (std::size_t step = 0; step < paths.size(); ++step) {
    const auto& path = paths[at];
    merged.insert(merged.end(), path.begin(), path.end() - 1);
    const auto next = path_from.find(path.back());
    if (next == path_from.end() || (next->second == 0) != (step + 1 == paths.size()))
      throw MethodError(
          fmt::format("quad mesh: the cells around surface sample {} do not close "
                      "around it",
                      centre));
    at = next->second;
  }
  std::vector<std::uint32_t> sorted = merged;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return {};
  return merged;
}

// A face of more than 4 vertices as quads fanned from its first vertex, one triangle last when
// its vertex count is odd.
void add_split(PolygonMesh& mesh, std::span<const std::uint32_t> v) {
  std::size_t c = 1;
  for (; c + 2 < v.size(); c += 2) {
    const std::array<std::uint32_t, 4> quad{v[0], v[c], v[c + 1], v[c + 2]};
    mesh.add_face(quad);
  }
  if (c + 1 < v.size()) {
    const std::array<std::uint32_t, 3> triangle{v[0], v[c], v[c + 1]};
    mesh.add_face(triangle);
  }
}

}  // namespace

QuadMeshResult quad_mesh(const ChartGrids& grids, const ChartField<Eigen::Vector3d>& positions,
                         const QuadMeshOptions& options) {
  if (options.stride < 1 || options.stride > 1024)
    throw UsageError(fmt::format("quad mesh: stride must be in 1 … 1024 (got {})", options.stride));
  const GridLayout& l = *grids.layout;
  if (positions.layout == nullptr || positions.layout->width != l.width ||
      positions.layout->height != l.height || positions.layout->halo != l.halo ||
      positions.values.size() != l.size())
    throw UsageError("quad mesh: the positions are not a field of these chart grids");
  const TexelTopology& t = grids.topology;
  if (t.num_samples() >= kNone)
    throw UsageError(fmt::format("quad mesh: {} samples is more than 2^32 - 1", t.num_samples()));
  QuadMeshResult result;

  std::vector<int> stride(t.num_charts(), 1);
  std::vector<std::uint8_t> kept(t.num_samples(), 0);
  for (std::size_t c = 0; c < t.num_charts(); ++c) {
    const auto k = static_cast<Index>(c);
    const std::int64_t w = t.rectangles[k].width, h = t.rectangles[k].height;
    if (w % options.stride == 0 && h % options.stride == 0)
      stride[k] = options.stride;
    else
      result.charts_not_strided.push_back(k);
    for (std::int64_t j = 0; j <= h; j += stride[k])
      for (std::int64_t i = 0; i <= w; i += stride[k])
        kept[t.sample_of_local[t.local(k, i, j)]] = 1;
  }
  // Stars are where the grid is not regular (and every T-junction): they keep their vertex.
  for (const CornerStar& star : t.stars) kept[star.sample] = 1;

  Faces faces = cell_faces(t, stride, kept);

  // The paper's n-gons: the faces around each interior extraordinary sample as one polygon.
  std::vector<std::uint8_t> dropped(t.num_samples(), 0);
  std::vector<std::vector<std::uint32_t>> polygon;  // merged faces, by their slot below
  std::vector<std::size_t> slot_of_face(faces.size(), kNone);
  std::vector<std::uint8_t> merged_slot;  // per slot: in an n-gon (the n-gon is its first slot)
  if (!options.split_ngons) {
    std::vector<std::uint32_t> centre_slot(t.num_samples(), kNone);
    std::vector<std::uint32_t> centres;
    std::vector<std::size_t> star_of_centre;
    for (std::size_t n = 0; n < t.stars.size(); ++n)
      if (t.stars[n].extraordinary && !t.stars[n].boundary) {
        centre_slot[t.stars[n].sample] = static_cast<std::uint32_t>(centres.size());
        centres.push_back(static_cast<std::uint32_t>(t.stars[n].sample));
        star_of_centre.push_back(n);
      }
    // The faces touching each centre, copied into polygon slots.
    std::vector<std::vector<std::size_t>> around(centres.size());
    for (std::size_t f = 0; f < faces.size(); ++f)
      for (std::uint32_t c = faces.start[f]; c < faces.start[f + 1]; ++c) {
        const std::uint32_t slot = centre_slot[faces.corners[c]];
        if (slot == kNone) continue;
        if (slot_of_face[f] == kNone) {
          slot_of_face[f] = polygon.size();
          polygon.emplace_back(faces.corners.begin() + faces.start[f],
                               faces.corners.begin() + faces.start[f + 1]);
        }
        around[slot].push_back(slot_of_face[f]);
      }
    merged_slot.assign(polygon.size(), 0);
    for (std::size_t n = 0; n < centres.size(); ++n) {
      // A centre on another n-gon's cells keeps its vertex: the n-gons stay 2n-gons, never one
      // polygon around two centres.
      if (std::any_of(around[n].begin(), around[n].end(),
                      [&](std::size_t s) { return merged_slot[s] != 0; })) {
        ++result.ngons_skipped;
        continue;
      }
      std::vector<std::uint32_t> merged = merge_around(centres[n], around[n], polygon);
      if (merged.empty()) {
        ++result.ngons_skipped;
        continue;
      }
      for (const std::size_t s : around[n]) {
        polygon[s].clear();
        merged_slot[s] = 1;
      }
      polygon[around[n].front()] = std::move(merged);
      dropped[centres[n]] = 1;
      ++result.ngons_by_valence[t.stars[star_of_centre[n]].valence];
    }
  }

  // Vertices: the kept samples in id order, less the n-gons' centres.
  std::vector<std::uint32_t> vertex_of_sample(t.num_samples(), kNone);
  for (std::size_t p = 0; p < t.num_samples(); ++p) {
    if (kept[p] == 0 || dropped[p] != 0) continue;
    vertex_of_sample[p] = static_cast<std::uint32_t>(result.sample_of_vertex.size());
    result.sample_of_vertex.push_back(p);
    const auto [k, at] = t.chart_texel(t.owner[p]);
    result.mesh.positions.push_back(positions.at(k, at[0], at[1]));
  }

  PolygonMesh& mesh = result.mesh;
  std::vector<std::uint32_t> corners;
  const auto emit = [&](std::span<const std::uint32_t> samples, Index chart,
                        const std::array<std::int32_t, 2>* texel) {
    corners.clear();
    for (const std::uint32_t p : samples) corners.push_back(vertex_of_sample[p]);
    const std::size_t before = mesh.num_faces(), first_corner = mesh.face_vertices.size();
    if (options.split_ngons && corners.size() > 4)
      add_split(mesh, corners);
    else
      mesh.add_face(corners);
    for (std::size_t f = before; f < mesh.num_faces(); ++f) result.face_chart.push_back(chart);
    // A split face's corners are its own corners, fanned: find each one's texel by its vertex.
    for (std::size_t c = first_corner; c < mesh.face_vertices.size(); ++c) {
      if (texel == nullptr) {
        result.corner_texel.push_back({-1, -1});
        continue;
      }
      const auto pos = std::find(corners.begin(), corners.end(), mesh.face_vertices[c]);
      result.corner_texel.push_back(texel[pos - corners.begin()]);
    }
  };
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::size_t slot = slot_of_face[f];
    if (slot == kNone || merged_slot[slot] == 0) {
      const std::span<const std::uint32_t> samples(faces.corners.data() + faces.start[f],
                                                   faces.start[f + 1] - faces.start[f]);
      emit(samples, faces.chart[f], faces.texel.data() + faces.start[f]);
    } else if (!polygon[slot].empty()) {
      emit(polygon[slot], kInvalidIndex, nullptr);
    }
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) ++result.faces_by_size[mesh.face_size(f)];
  return result;
}

}  // namespace rectatlas::pde
