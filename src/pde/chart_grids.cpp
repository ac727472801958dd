// Building the chart grids of an atlas, and the transfers between vertices, grids and images.

#include <rectatlas/chart/border_table.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/chart_grids.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rectatlas::pde {

namespace {

// make_chart_grids() in the current task arena.
ChartGrids build(const chart::ChartSet& charts, const atlas::Atlas& atlas,
                 const GridOptions& options) {
  const mesh::Stopwatch total;
  mesh::Stopwatch lap;
  ChartGrids g;
  g.topology = texel_topology(charts.rectangles, chart::border_table(charts));
  g.layout = grid_layout(g.topology, options.halo);
  g.seconds.topology = lap.lap();

  atlas::GeometryImageOptions gio;
  gio.threads = options.threads;
  gio.normals = false;
  gio.locations = true;
  const atlas::GeometryImage image = atlas::sample_geometry(charts, atlas, gio);
  const TexelTopology& t = g.topology;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  g.positions = ChartField<Eigen::Vector3d>(g.layout, Eigen::Vector3d(nan, nan, nan));
  g.locations.resize(t.num_local());
  for_each_core(*g.layout, [&](Index k, std::int64_t i, std::int64_t j, std::size_t s) {
    const auto [x, y] = atlas::atlas_pixel(atlas.charts[k], t.rectangles[k], i, j);
    const std::size_t px = image.index(x, y);
    g.positions.values[s] = image.positions[px];
    g.locations[t.local(k, i, j)] = image.locations[px];
  });
  g.seconds.sampling = lap.lap();

  HaloOptions ho;
  // Positions beyond the mesh boundary stay NaN: the one-sided differences see no surface there.
  ho.boundary = Boundary::kDirichlet;
  const HaloPlan positions_plan = halo_plan(t, g.layout, ho);
  exchange(positions_plan, g.positions, false, Eigen::Vector3d(nan, nan, nan));
  ho.boundary = options.boundary;
  g.halo = options.boundary == Boundary::kDirichlet ? positions_plan : halo_plan(t, g.layout, ho);
  g.seconds.halo = lap.lap();
  g.operators = surface_operators(t, g.positions);
  g.seconds.operators = lap.lap();
  g.seconds.total = total.seconds();
  return g;
}

}  // namespace

ChartGrids make_chart_grids(const chart::ChartSet& charts, const atlas::Atlas& atlas,
                            const GridOptions& options) {
  if (options.threads < 0)
    throw UsageError(fmt::format("chart grids: threads {} < 0", options.threads));
  return mesh::in_arena(options.threads, [&] { return build(charts, atlas, options); });
}

namespace {

template <class T>
T interpolate(std::span<const T> values, const Mesh& mesh, const atlas::SurfacePoint& p) {
  const auto v = mesh.vertices(Face(p.face));
  using Scalar = scalar_t<T>;
  return values[v[0].idx()] * static_cast<Scalar>(p.weights[0]) +
         values[v[1].idx()] * static_cast<Scalar>(p.weights[1]) +
         values[v[2].idx()] * static_cast<Scalar>(p.weights[2]);
}

}  // namespace

template <class T>
ChartField<T> sample_vertex_field(const ChartGrids& g, const chart::ChartSet& charts,
                                  std::span<const T> values) {
  if (values.size() < charts.mesh.num_vertices())
    throw UsageError(fmt::format("sample_vertex_field: {} values for {} vertices", values.size(),
                                 charts.mesh.num_vertices()));
  const TexelTopology& t = g.topology;
  ChartField<T> f(g.layout, zero<T>());
  for_each_core(*g.layout, [&](Index k, std::int64_t i, std::int64_t j, std::size_t s) {
    f.values[s] =
        interpolate(values, charts.mesh, g.locations[t.owner[t.sample_of_local[t.local(k, i, j)]]]);
  });
  exchange(g.halo, f);
  return f;
}

template <class T>
std::vector<T> read_at_vertices(const ChartGrids& g, const chart::ChartSet& charts,
                                const ChartField<T>& field, std::size_t count) {
  const Mesh& mesh = charts.mesh;
  if (count > mesh.num_vertices())
    throw UsageError(
        fmt::format("read_at_vertices: {} vertices asked of {}", count, mesh.num_vertices()));
  std::vector<T> out(count, zero<T>());
  std::vector<char> done(count, 0);
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    const Index k = charts.clustering.face_cluster[f.idx()];
    const chart::ChartRectangle& r = g.topology.rectangles[k];
    for (int c = 0; c < 3; ++c) {
      if (v[c].idx() >= count || done[v[c].idx()]) continue;
      done[v[c].idx()] = 1;
      const Eigen::Vector2d& u = charts.corner_uv[f.idx()][static_cast<std::size_t>(c)];
      const double x = std::clamp(u.x(), 0.0, static_cast<double>(r.width));
      const double y = std::clamp(u.y(), 0.0, static_cast<double>(r.height));
      const auto i = std::min<std::int64_t>(static_cast<std::int64_t>(x), r.width - 1);
      const auto j = std::min<std::int64_t>(static_cast<std::int64_t>(y), r.height - 1);
      const double a = x - static_cast<double>(i), b = y - static_cast<double>(j);
      using Scalar = scalar_t<T>;
      const auto s = [](double w) { return static_cast<Scalar>(w); };
      out[v[c].idx()] =
          field.at(k, i, j) * s((1 - a) * (1 - b)) + field.at(k, i + 1, j) * s(a * (1 - b)) +
          field.at(k, i, j + 1) * s((1 - a) * b) + field.at(k, i + 1, j + 1) * s(a * b);
    }
  }
  return out;
}

template <class T>
std::vector<T> to_atlas_image(const ChartGrids& g, const atlas::Atlas& atlas,
                              const ChartField<T>& field, const T& background) {
  std::vector<T> out(static_cast<std::size_t>(atlas.width) * static_cast<std::size_t>(atlas.height),
                     background);
  const TexelTopology& t = g.topology;
  for (Index k = 0; k < t.num_charts(); ++k) {
    const chart::ChartRectangle& r = t.rectangles[k];
    for (std::int64_t j = 0; j <= r.height; ++j)
      for (std::int64_t i = 0; i <= r.width; ++i) {
        const auto [x, y] = atlas::atlas_pixel(atlas.charts[k], r, i, j);
        out[static_cast<std::size_t>(y) * static_cast<std::size_t>(atlas.width) +
            static_cast<std::size_t>(x)] = field.at(k, i, j);
      }
  }
  return out;
}

#define RECTATLAS_PDE_TRANSFERS(T)                                                         \
  template ChartField<T> sample_vertex_field<T>(const ChartGrids&, const chart::ChartSet&, \
                                                std::span<const T>);                       \
  template std::vector<T> read_at_vertices<T>(const ChartGrids&, const chart::ChartSet&,   \
                                              const ChartField<T>&, std::size_t);          \
  template std::vector<T> to_atlas_image<T>(const ChartGrids&, const atlas::Atlas&,        \
                                            const ChartField<T>&, const T&);
RECTATLAS_PDE_TRANSFERS(float)
RECTATLAS_PDE_TRANSFERS(double)
RECTATLAS_PDE_TRANSFERS(Eigen::Vector3d)
RECTATLAS_PDE_TRANSFERS(Eigen::Vector3f)
#undef RECTATLAS_PDE_TRANSFERS

}  // namespace rectatlas::pde
