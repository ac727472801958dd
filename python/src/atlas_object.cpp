#include "atlas_object.h"

#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/mesh/closest_point.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>

#include <atlas_report.h>
#include <mesh_report.h>

#include "convert.h"

namespace rectatlas::python {

void make_atlas_data(AtlasData& data, const mesh::RepairOptions& repair,
                     const ProgressHook& progress) {
  const mesh::Stopwatch total;
  progress("repairing");
  data.repaired = mesh::repair(data.input, repair);
  rectatlas::AtlasOptions options = data.options;
  options.cluster.progress = [progress](int, std::size_t, double) {
    progress("clustering");
    return true;
  };
  options.chart.progress = [progress](const std::string& stage) { progress(stage); };
  options.progress = options.chart.progress;
  progress("clustering");
  const mesh::Stopwatch lap;
  data.made = make_atlas(data.repaired.mesh, options);
  data.seconds_make_atlas = lap.seconds();
  const chart::ChartSet& cs = data.made.charts;
  data.single = atlas::side_by_side(data.made.atlas);
  data.faces = mesh::mesh_triangles(cs.mesh);
  data.uv = atlas::atlas_uv(cs, data.made.atlas);
  data.report = cli::atlas_json(cs, data.made.atlas, data.made.metrics, data.options);
  data.report["input"] = cli::mesh_report(data.repaired.mesh, &data.repaired.report);
  data.seconds_total = total.seconds();
}

const Provenance& provenance(AtlasData& data) {
  if (data.provenance) return *data.provenance;
  const chart::ChartSet& cs = data.made.charts;
  const Mesh& out = cs.mesh;
  const Mesh& base = data.made.mesh;
  const Mesh& repaired = data.repaired.mesh;
  // The faces Phase I ran on, as faces of the repaired mesh: the same ones, or after the
  // bisection of long edges the one each lies in (found from its centroid, strictly inside).
  std::vector<Index> base_face(base.num_faces());
  if (data.made.refine.refined) {
    const mesh::TriangleTree tree(repaired, data.options.chart.threads);
    mesh::in_arena(data.options.chart.threads, [&] {
      mesh::parallel_for(base.num_faces(), 256, [&](std::size_t f) {
        const auto v = base.vertices(Face(static_cast<Index>(f)));
        const Eigen::Vector3d c =
            (base.position(v[0]) + base.position(v[1]) + base.position(v[2])) / 3.0;
        base_face[f] = tree.closest(c).triangle;
      });
    });
  } else {
    for (std::size_t f = 0; f < base_face.size(); ++f) base_face[f] = static_cast<Index>(f);
  }
  Provenance p;
  p.source_face.resize(out.num_faces());
  for (std::size_t f = 0; f < out.num_faces(); ++f)
    p.source_face[f] = data.repaired.source_face[base_face[cs.source_face[f].idx()]];
  const std::size_t n = out.num_vertices();
  p.vertex_source.assign(n, -1);
  for (std::size_t v = 0; v < std::min(n, repaired.num_vertices()); ++v)
    p.vertex_source[v] = data.repaired.source_vertex[v];
  p.vertex_face.assign(n, -1);
  for (std::size_t f = 0; f < data.faces.size(); ++f)
    for (const Index v : data.faces[f])
      if (p.vertex_face[v] < 0) p.vertex_face[v] = p.source_face[f];
  p.vertex_barycentric.assign(n, Eigen::Vector3d::Zero());
  const PolygonSoup& in = data.input;
  for (std::size_t v = 0; v < n; ++v) {
    if (p.vertex_face[v] < 0) continue;
    const std::size_t first = in.face_start[static_cast<std::size_t>(p.vertex_face[v])];
    const auto corner = [&](std::size_t k) { return in.positions[in.face_vertices[first + k]]; };
    p.vertex_barycentric[v] =
        mesh::closest_point_on_triangle(out.position(Vertex(static_cast<Index>(v))), corner(0),
                                        corner(1), corner(2))
            .barycentric;
  }
  data.provenance = std::move(p);
  return *data.provenance;
}

const pde::ChartGrids& chart_grids(AtlasData& data, int halo, pde::Boundary boundary) {
  const std::lock_guard lock(data.grids_mutex);
  const std::pair<int, int> key{halo, static_cast<int>(boundary)};
  auto it = data.grids.find(key);
  if (it == data.grids.end()) {
    pde::GridOptions go;
    go.halo = halo;
    go.boundary = boundary;
    go.threads = data.options.chart.threads;
    pde::ChartGrids made;
    mesh::in_arena(go.threads,
                   [&] { made = pde::make_chart_grids(data.made.charts, data.single, go); });
    it = data.grids.emplace(key, std::move(made)).first;
  }
  return it->second;
}

namespace {

// The sampled geometry as numpy arrays, rows top first as in the EXR files the CLI writes.
struct GeometryImageData {
  py::array positions, normals, mask;
  std::int64_t width = 0, height = 0;
};

GeometryImageData geometry_image(AtlasData& data, bool normals) {
  atlas::GeometryImage g;
  {
    const py::gil_scoped_release release;
    atlas::GeometryImageOptions o;
    o.threads = data.options.chart.threads;
    o.normals = normals;
    g = atlas::sample_geometry(data.made.charts, data.single, o);
  }
  GeometryImageData out;
  out.width = g.width;
  out.height = g.height;
  out.positions = top_first(g.positions, g.width, g.height);
  if (normals) out.normals = top_first(g.normals, g.width, g.height);
  out.mask = top_first<bool>(g.mask, g.width, g.height);
  return out;
}

}  // namespace

void bind_atlas_class(py::module_& m) {
  py::class_<GeometryImageData>(m, "GeometryImage",
                                "The surface sampled at every texel of the atlas: rows top first "
                                "(row r is atlas pixel row H−1−r), as in positions.exr")
      .def_readonly("positions", &GeometryImageData::positions, "(H, W, 3) float32; 0 off charts")
      .def_readonly("normals", &GeometryImageData::normals,
                    "(H, W, 3) float32 unit normals, or None when not asked for")
      .def_readonly("mask", &GeometryImageData::mask, "(H, W) bool: True at chart samples")
      .def_readonly("width", &GeometryImageData::width)
      .def_readonly("height", &GeometryImageData::height);

  using Data = AtlasData;
  py::class_<Data, std::shared_ptr<Data>>(
      m, "Atlas",
      "The result of rectatlas.make_atlas(). Arrays are read-only views of the result (no "
      "copy) unless said otherwise; they stay valid while any of them or the atlas is alive.")
      .def_property_readonly(
          "vertices",
          [](const py::object& self) {
            return view_rows(self.cast<Data&>().made.charts.mesh.positions(), self);
          },
          "(k, 3) float64: the output mesh's vertices: the repaired input's first, in its "
          "order, then those inserted on its edges")
      .def_property_readonly(
          "faces",
          [](const py::object& self) { return view_triangles(self.cast<Data&>().faces, self); },
          "(m, 3) uint32: the output mesh's triangles, numbered chart by chart")
      .def_property_readonly(
          "uv", [](const py::object& self) { return view_corners(self.cast<Data&>().uv, self); },
          "(m, 3, 2) float64: per face corner, its UV in its chart's texture, origin lower "
          "left, texel centres at (X+0.5)/W (mesh.obj's vt)")
      .def_property_readonly(
          "uv_texels",
          [](const py::object& self) {
            return view_corners(self.cast<Data&>().made.charts.corner_uv, self);
          },
          "(m, 3, 2) float64: per face corner, its texel coordinates in its chart's "
          "rectangle [0, w] x [0, h], before the placement")
      .def_property_readonly("chart_of_face", vector_property<Data>([](Data & d) -> const auto& {
                               return d.made.charts.clustering.face_cluster;
                             }),
                             "(m,) uint32: per output face, its chart")
      .def_property_readonly("source_face", vector_property<Data>([](Data & d) -> const auto& {
                               return provenance(d).source_face;
                             }),
                             "(m,) int64: per output face, the input face it lies in")
      .def_property_readonly(
          "vertex_source", vector_property<Data>([](Data & d) -> const auto& {
            return provenance(d).vertex_source;
          }),
          "(k,) int64: per output vertex, the input vertex it is, or -1 for a vertex inserted "
          "on an input edge (or inside a face, after the bisection of long edges)")
      .def_property_readonly("vertex_face", vector_property<Data>([](Data & d) -> const auto& {
                               return provenance(d).vertex_face;
                             }),
                             "(k,) int64: per output vertex, an input face that holds it")
      .def_property_readonly(
          "vertex_barycentric",
          [](const py::object& self) {
            return view_rows(provenance(self.cast<Data&>()).vertex_barycentric, self);
          },
          "(k, 3) float64: per output vertex, its weights of vertex_face's three corners (in "
          "the input's corner order): a vertex inserted on an edge has one weight 0")
      .def_property_readonly(
          "chart_sizes",
          [](const Data& d) {
            const auto& r = d.made.charts.rectangles;
            std::vector<std::int64_t> v;
            for (const auto& c : r) v.insert(v.end(), {c.width, c.height});
            return copy_array(v, {static_cast<py::ssize_t>(r.size()), 2});
          },
          "(c, 2) int64: per chart, its rectangle's w and h in texels (a copy)")
      .def_property_readonly(
          "chart_placements",
          [](const Data& d) {
            const auto& p = d.made.atlas.charts;
            std::vector<std::int64_t> v;
            for (const auto& c : p)
              v.insert(v.end(),
                       {c.x, c.y, c.rotated ? 1 : 0, static_cast<std::int64_t>(c.texture)});
            return copy_array(v, {static_cast<py::ssize_t>(p.size()), 4});
          },
          "(c, 4) int64: per chart, x, y (its sample (0, 0)'s pixel), rotated (a quarter turn "
          "counter-clockwise) and its texture (a copy)")
      .def_property_readonly("width", [](const Data& d) { return d.made.atlas.width; })
      .def_property_readonly("height", [](const Data& d) { return d.made.atlas.height; })
      .def_property_readonly(
          "gamma", [](const Data& d) { return d.made.charts.gamma; },
          "texels per unit of surface length")
      .def_property_readonly(
          "textures",
          [](const Data& d) {
            py::list out;
            for (const auto& t : d.made.atlas.textures)
              out.append(py::make_tuple(t.width, t.height));
            return out;
          },
          "list of (width, height): one atlas, or one texture per chart")
      .def_property_readonly(
          "metrics", [](const Data& d) { return to_python(d.report["metrics"]); },
          "dict: stretch_efficiency (SE), packing_efficiency (PE), texture_efficiency (TE), "
          "l2_stretch, max_stretch, and SE and max stretch before the optimization")
      .def_property_readonly(
          "borders", [](const Data& d) { return to_python(d.report["borders"]); },
          "list of dict: the border table (atlas.json's 'borders'): per run of a chart side, "
          "the neighbour chart, its side and the texel offsets that meet")
      .def_property_readonly(
          "report", [](const Data& d) { return to_python(d.report); },
          "dict: atlas.json as `rectatlas atlas` writes it, less 'seconds' and 'memory'")
      .def_property_readonly(
          "refined", [](const Data& d) { return d.made.refine.refined; },
          "the long edges were bisected before Phase I (refine)")
      .def_property_readonly(
          "seconds",
          [](const Data& d) {
            py::dict s;
            s["make_atlas"] = d.seconds_make_atlas;
            s["total"] = d.seconds_total;
            return s;
          },
          "dict: make_atlas, the C++ pipeline; total, with the repair and the result's arrays")
      .def(
          "geometry_image", [](Data& d, bool normals) { return geometry_image(d, normals); },
          py::kw_only(), py::arg("normals") = true,
          "Samples the surface at every texel of the atlas (per-chart textures laid side by "
          "side): positions, normals and the mask, rows top first. A new array each call.")
      .def("__repr__", [](const Data& d) {
        return "<rectatlas.Atlas " + std::to_string(d.made.charts.rectangles.size()) +
               " charts in " + std::to_string(d.made.atlas.width) + "x" +
               std::to_string(d.made.atlas.height) + ", " +
               std::to_string(d.made.charts.mesh.num_faces()) + " faces>";
      });
}

}  // namespace rectatlas::python
