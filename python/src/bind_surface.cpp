// The geometry applications of §7 on an atlas: Atlas.smooth (feature-preserving smoothing of the
// geometry image) and Atlas.quad_mesh (the atlas's quad mesh, optionally Catmull–Clark refined).

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/pde/catmull_clark.h>
#include <rectatlas/pde/quad_mesh.h>
#include <rectatlas/pde/smoothing.h>

#include <fmt/format.h>

#include <limits>

#include "atlas_object.h"
#include "bindings.h"
#include "convert.h"

namespace rectatlas::python {
namespace {

// A polygon mesh as compressed rows, with what the quad mesh knows of its faces.
// NOLINTNEXTLINE(bugprone-exception-escape): nlohmann::json's noexcept move checks an invariant
struct PolygonsData {
  PolygonMesh mesh;
  std::vector<std::int64_t> face_chart;  // −1 for the paper's n-gons
  std::vector<std::array<std::int32_t, 2>> corner_texel;
  std::vector<Eigen::Vector3d> normals;  // limit normals, or empty
  nlohmann::json info;
};

// Smoothed positions on the chart grids they were smoothed on.
// NOLINTNEXTLINE(bugprone-exception-escape): nlohmann::json's noexcept move checks an invariant
struct SmoothedData {
  std::shared_ptr<AtlasData> atlas;
  int halo = 0;
  pde::ChartField<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> at_vertices;
  nlohmann::json info;
};

std::shared_ptr<SmoothedData> smooth(const std::shared_ptr<AtlasData>& d, const std::string& method,
                                     int iterations, double sigma_spatial, double sigma_range,
                                     double sigma_normal, int normal_iterations, int kernel_radius,
                                     const py::object& progress) {
  pde::SmoothingOptions o;
  if (method == "mid-normal")
    o.method = pde::SmoothingMethod::kMidNormal;
  else if (method == "fleishman")
    o.method = pde::SmoothingMethod::kFleishman;
  else
    throw UsageError("method: expected \"mid-normal\" or \"fleishman\", got \"" + method + "\"");
  if (kernel_radius < 1 || kernel_radius > 4)
    throw UsageError(fmt::format("kernel_radius: {} is not in [1, 4]", kernel_radius));
  o.iterations = iterations;
  o.sigma_spatial = sigma_spatial;
  o.sigma_range = sigma_range;
  o.sigma_normal = sigma_normal;
  o.normal_iterations = normal_iterations;
  o.kernel_radius = kernel_radius;
  const ProgressHook hook(progress);
  o.progress = [hook](int done, int total) {
    hook("smoothing", static_cast<double>(done) / std::max(1, total));
    return true;
  };
  auto out = std::make_shared<SmoothedData>();
  out->atlas = d;
  out->halo = kernel_radius;
  pde::SmoothingResult r;
  {
    const py::gil_scoped_release release;
    // As `rectatlas smooth`: no samples beyond the mesh boundary take part.
    const pde::ChartGrids& grids = chart_grids(*d, kernel_radius, pde::Boundary::kDirichlet);
    mesh::in_arena(d->options.chart.threads, [&] {
      r = pde::smooth_positions(grids, o);
      out->at_vertices = pde::read_at_vertices(grids, d->made.charts, r.positions,
                                               d->made.charts.mesh.num_vertices());
    });
  }
  out->positions = std::move(r.positions);
  out->info = {{"iterations", r.iterations},   {"sigma_spatial", r.sigma_spatial},
               {"sigma_range", r.sigma_range}, {"sigma_normal", r.sigma_normal},
               {"spacing", r.spacing},         {"mean_move", r.mean_move},
               {"max_move", r.max_move},       {"seconds", r.seconds_setup + r.seconds_iterations}};
  return out;
}

py::array smoothed_image(const SmoothedData& s) {
  AtlasData& d = *s.atlas;
  std::vector<Eigen::Vector3d> image;
  {
    const py::gil_scoped_release release;
    const pde::ChartGrids& grids = chart_grids(d, s.halo, pde::Boundary::kDirichlet);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    image = pde::to_atlas_image(grids, d.single, s.positions, Eigen::Vector3d(nan, nan, nan));
  }
  return top_first(image, d.single.width, d.single.height);
}

std::shared_ptr<PolygonsData> quad_mesh(const std::shared_ptr<AtlasData>& d, int stride,
                                        bool split_ngons, int subdivide, bool limit,
                                        const py::object& smoothed) {
  const SmoothedData* s = smoothed.is_none() ? nullptr : &smoothed.cast<const SmoothedData&>();
  if (s != nullptr && s->atlas != d)
    throw UsageError("smoothed: the result of another atlas's smooth()");
  if (subdivide < 0 || subdivide > 6)
    throw UsageError(fmt::format("subdivide: {} is not in [0, 6]", subdivide));
  auto out = std::make_shared<PolygonsData>();
  {
    const py::gil_scoped_release release;
    const pde::ChartGrids& grids =
        s != nullptr ? chart_grids(*d, s->halo, pde::Boundary::kDirichlet) : chart_grids(*d);
    pde::QuadMeshOptions qo;
    qo.stride = stride;
    qo.split_ngons = split_ngons;
    mesh::in_arena(d->options.chart.threads, [&] {
      pde::QuadMeshResult q =
          pde::quad_mesh(grids, s != nullptr ? s->positions : grids.positions, qo);
      out->info["faces_by_size"] = nlohmann::json::object();
      for (const auto& [size, count] : q.faces_by_size)
        out->info["faces_by_size"][std::to_string(size)] = count;
      out->info["ngons_by_valence"] = nlohmann::json::object();
      for (const auto& [valence, count] : q.ngons_by_valence)
        out->info["ngons_by_valence"][std::to_string(valence)] = count;
      out->info["charts_not_strided"] = q.charts_not_strided.size();
      if (subdivide == 0) {
        out->mesh = std::move(q.mesh);
        for (const Index c : q.face_chart)
          out->face_chart.push_back(c == kInvalidIndex ? -1 : static_cast<std::int64_t>(c));
        out->corner_texel = std::move(q.corner_texel);
        return;
      }
      pde::CatmullClarkOptions co;
      co.levels = subdivide;
      co.limit = limit;
      pde::CatmullClarkResult refined = pde::catmull_clark(q.mesh, co);
      out->mesh = std::move(refined.mesh);
      out->normals = std::move(refined.normals);
    });
  }
  return out;
}

}  // namespace

void bind_surface(py::module_& m) {
  py::class_<PolygonsData, std::shared_ptr<PolygonsData>>(
      m, "Polygons",
      "A polygon mesh as compressed rows: face f is face_vertices[face_start[f]:face_start[f+1]]")
      .def_property_readonly(
          "vertices",
          [](const py::object& self) {
            return view_rows(self.cast<const PolygonsData&>().mesh.positions, self);
          },
          "(q, 3) float64, no copy")
      .def_property_readonly("face_start", vector_property<PolygonsData>([
                             ](const PolygonsData& p) -> const auto& { return p.mesh.face_start; }),
                             "(f + 1,) uint32, no copy")
      .def_property_readonly(
          "face_vertices", vector_property<PolygonsData>([](const PolygonsData& p) -> const auto& {
            return p.mesh.face_vertices;
          }),
          "(corners,) uint32, no copy")
      .def_property_readonly(
          "quads",
          [](const py::object& self) {
            const PolygonMesh& p = self.cast<const PolygonsData&>().mesh;
            for (std::size_t f = 0; f < p.num_faces(); ++f)
              if (p.face_size(f) != 4)
                throw UsageError(fmt::format(
                    "quads: face {} has {} vertices (the paper's n-gons at extraordinary "
                    "samples, or a stride that left a chart whole); read face_start and "
                    "face_vertices, or pass split_ngons=True",
                    f, p.face_size(f)));
            return view(p.face_vertices.data(),
                        {static_cast<py::ssize_t>(p.num_faces()), py::ssize_t{4}}, self);
          },
          "(f, 4) uint32 when every face is a quad (no copy); else UsageError")
      .def_property_readonly(
          "face_chart", vector_property<PolygonsData>([](const PolygonsData& p) -> const auto& {
            return p.face_chart;
          }),
          "(f,) int64: per face, the chart whose texel cell it is, -1 for an n-gon (empty after "
          "subdivision)")
      .def_property_readonly(
          "corner_texel",
          [](const py::object& self) {
            const auto& v = self.cast<const PolygonsData&>().corner_texel;
            return view(v.empty() ? nullptr : v.front().data(),
                        {static_cast<py::ssize_t>(v.size()), py::ssize_t{2}}, self);
          },
          "(corners, 2) int32: per corner, its texel in face_chart's frame, (-1, -1) on an "
          "n-gon (empty after subdivision)")
      .def_property_readonly(
          "normals",
          [](const py::object& self) -> py::object {
            const auto& v = self.cast<const PolygonsData&>().normals;
            if (v.empty()) return py::none();
            return view_rows(v, self);
          },
          "(q, 3) float64 limit-surface normals with limit=True, else None")
      .def_property_readonly("info", [](const PolygonsData& p) { return to_python(p.info); });

  py::class_<SmoothedData, std::shared_ptr<SmoothedData>>(
      m, "Smoothed", "The geometry image smoothed on the chart grids (Atlas.smooth)")
      .def_property_readonly(
          "vertices",
          [](const py::object& self) {
            return view_rows(self.cast<const SmoothedData&>().at_vertices, self);
          },
          "(k, 3) float64: every output vertex moved onto the smoothed surface (no copy)")
      .def("image", &smoothed_image,
           "(H, W, 3) float32: the smoothed positions over the atlas, rows top first, NaN off "
           "the charts (a new array)")
      .def_property_readonly("info", [](const SmoothedData& s) { return to_python(s.info); });

  auto atlas =
      py::reinterpret_borrow<py::class_<AtlasData, std::shared_ptr<AtlasData>>>(m.attr("Atlas"));
  const pde::SmoothingOptions so;
  atlas.def("smooth", &smooth, py::kw_only(), py::arg("method") = "mid-normal",
            py::arg("iterations") = so.iterations, py::arg("sigma_spatial") = so.sigma_spatial,
            py::arg("sigma_range") = so.sigma_range, py::arg("sigma_normal") = so.sigma_normal,
            py::arg("normal_iterations") = so.normal_iterations,
            py::arg("kernel_radius") = so.kernel_radius, py::arg("progress") = py::none(),
            "Feature-preserving bilateral smoothing of the geometry image on the chart grids "
            "(`rectatlas smooth`; docs/pde.md). 0 for a width or iterations: the CLI's default.");
  const pde::QuadMeshOptions qo;
  atlas.def("quad_mesh", &quad_mesh, py::kw_only(), py::arg("stride") = qo.stride,
            py::arg("split_ngons") = qo.split_ngons, py::arg("subdivide") = 0,
            py::arg("limit") = false, py::arg("smoothed") = py::none(),
            "The atlas's quad mesh: one quad per texel cell (every stride-th sample), the "
            "paper's n-gons at extraordinary samples (`rectatlas quad-mesh`). subdivide L: L "
            "Catmull-Clark levels (OpenSubdiv), limit: onto the limit surface with its normals. "
            "smoothed: a Smoothed of this atlas, whose positions the quads take.");
}

}  // namespace rectatlas::python
