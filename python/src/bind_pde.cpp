// The §7 applications on an atlas: Atlas.geodesic_distance and Atlas.reaction_diffusion.

#include <rectatlas/mesh/closest_point.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/pde/geodesics.h>
#include <rectatlas/pde/reaction_diffusion.h>

#include <fmt/format.h>

#include <limits>

#include "atlas_object.h"
#include "bindings.h"
#include "convert.h"

namespace rectatlas::python {
namespace {

// A field on the surface: at the output vertices and as an atlas image.
struct FieldData {
  py::array vertices;  // (k,) float64
  py::array image;     // (H, W) float32, rows top first, NaN off the charts
  py::array image_b;   // the second species of reaction_diffusion, else None
  py::dict info;
};

std::vector<pde::GeodesicSource> geodesic_sources(AtlasData& d, const py::object& vertices,
                                                  const py::object& points) {
  std::vector<pde::GeodesicSource> sources;
  const Provenance& p = provenance(d);
  if (!vertices.is_none()) {
    // Input vertex → the first output vertex that is it.
    std::vector<Index> output(d.input.positions.size(), kInvalidIndex);
    for (std::size_t v = p.vertex_source.size(); v-- > 0;)
      if (p.vertex_source[v] >= 0)
        output[static_cast<std::size_t>(p.vertex_source[v])] = static_cast<Index>(v);
    const auto ids =
        py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(vertices);
    if (!ids || ids.ndim() != 1)
      throw UsageError("sources: expected a 1-D array of vertex indices");
    for (py::ssize_t k = 0; k < ids.size(); ++k) {
      const std::int64_t i = ids.data()[k];
      if (i < 0 || static_cast<std::size_t>(i) >= output.size())
        throw UsageError(fmt::format("sources: vertex {} is out of range ({} input vertices)", i,
                                     output.size()));
      if (output[static_cast<std::size_t>(i)] == kInvalidIndex)
        throw UsageError(
            fmt::format("sources: input vertex {} is not on the surface (no face uses it)", i));
      sources.push_back(pde::GeodesicSource::at_vertex(output[static_cast<std::size_t>(i)]));
    }
  }
  if (!points.is_none()) {
    const auto xyz = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
    if (!xyz || xyz.ndim() != 2 || xyz.shape(1) != 3)
      throw UsageError("points: expected an (s, 3) array of positions");
    const mesh::TriangleTree tree(d.made.charts.mesh, d.options.chart.threads);
    for (py::ssize_t k = 0; k < xyz.shape(0); ++k) {
      const Eigen::Vector3d q(xyz.at(k, 0), xyz.at(k, 1), xyz.at(k, 2));
      if (!q.allFinite()) throw UsageError(fmt::format("points: point {} is not finite", k));
      const mesh::ClosestPoint c = tree.closest(q);
      atlas::SurfacePoint s;
      s.face = c.triangle;
      s.weights = {c.barycentric.x(), c.barycentric.y(), c.barycentric.z()};
      sources.push_back(pde::GeodesicSource::at_point(s));
    }
  }
  if (sources.empty()) throw UsageError("geodesic_distance: give sources or points");
  return sources;
}

FieldData geodesic_distance(AtlasData& d, const py::object& vertices, const py::object& points,
                            int exact_rings, double max_distance) {
  const std::vector<pde::GeodesicSource> sources = geodesic_sources(d, vertices, points);
  pde::GeodesicOptions o;
  o.exact_rings = exact_rings;
  o.max_distance = max_distance;
  pde::GeodesicResult r;
  std::vector<double> at_vertices, image;
  {
    const py::gil_scoped_release release;
    const pde::ChartGrids& grids = chart_grids(d);
    mesh::in_arena(d.options.chart.threads, [&] {
      r = pde::geodesic_distance(grids, d.made.charts, sources, o);
      at_vertices =
          pde::geodesic_at_vertices(grids, d.made.charts, r, d.made.charts.mesh.num_vertices());
      image =
          pde::to_atlas_image(grids, d.single, r.field, std::numeric_limits<double>::quiet_NaN());
    });
  }
  FieldData out;
  out.vertices = copy_array(at_vertices, {static_cast<py::ssize_t>(at_vertices.size())});
  out.image = top_first(image, d.single.width, d.single.height);
  out.image_b = py::none();
  out.info["max_distance"] = r.max_value;
  out.info["reached"] = r.reached;
  out.info["seconds"] = r.seconds;
  return out;
}

FieldData reaction_diffusion(AtlasData& d, const std::string& model, int steps, double dt,
                             double length, bool implicit, bool mass_scaling, std::uint64_t seed,
                             const py::object& progress) {
  pde::ReactionDiffusionOptions o;
  if (model == "turing")
    o.model = pde::ReactionModel::kTuring;
  else if (model == "gray-scott")
    o.model = pde::ReactionModel::kGrayScott;
  else
    throw UsageError("model: expected \"turing\" or \"gray-scott\", got \"" + model + "\"");
  if (steps < 0) throw UsageError(fmt::format("steps: {} is negative", steps));
  o.steps = steps;
  o.dt = dt;
  o.length = length;
  o.steps_kind = implicit ? pde::StepKind::kImplicit : pde::StepKind::kExplicit;
  o.mass_scaling = mass_scaling;
  o.seed = seed;
  const ProgressHook hook(progress);
  o.progress = [hook](int done, int total) {
    hook("steps", static_cast<double>(done) / std::max(1, total));
    return true;
  };
  pde::ReactionDiffusionResult r;
  std::vector<float> a, b, at_vertices;
  {
    const py::gil_scoped_release release;
    const pde::ChartGrids& grids = chart_grids(d);
    mesh::in_arena(d.options.chart.threads, [&] {
      r = pde::reaction_diffusion(grids, o);
      const float nan = std::numeric_limits<float>::quiet_NaN();
      a = pde::to_atlas_image(grids, d.single, r.a, nan);
      b = pde::to_atlas_image(grids, d.single, r.b, nan);
      at_vertices =
          pde::read_at_vertices(grids, d.made.charts, r.a, d.made.charts.mesh.num_vertices());
    });
  }
  FieldData out;
  const std::vector<double> values(at_vertices.begin(), at_vertices.end());
  out.vertices = copy_array(values, {static_cast<py::ssize_t>(values.size())});
  out.image = top_first(a, d.single.width, d.single.height);
  out.image_b = top_first(b, d.single.width, d.single.height);
  out.info["steps"] = r.steps;
  out.info["dt"] = r.dt;
  out.info["stable_dt"] = r.stable_dt;
  out.info["implicit"] = r.implicit;
  out.info["length"] = r.length;
  out.info["seconds"] = r.seconds_setup + r.seconds_steps;
  return out;
}

}  // namespace

void bind_pde(py::module_& m) {
  py::class_<FieldData>(m, "Field", "A field on the surface, at the vertices and over the atlas")
      .def_readonly("vertices", &FieldData::vertices,
                    "(k,) float64: per output vertex (Atlas.vertices) — a new array")
      .def_readonly("image", &FieldData::image,
                    "(H, W) float32 over the atlas, rows top first, NaN off the charts")
      .def_readonly("image_b", &FieldData::image_b,
                    "reaction_diffusion's second species as image does, else None")
      .def_readonly("info", &FieldData::info, "dict: what the method reports");
  auto atlas =
      py::reinterpret_borrow<py::class_<AtlasData, std::shared_ptr<AtlasData>>>(m.attr("Atlas"));
  const pde::GeodesicOptions g;
  atlas.def("geodesic_distance", &geodesic_distance, py::arg("sources") = py::none(), py::kw_only(),
            py::arg("points") = py::none(), py::arg("exact_rings") = g.exact_rings,
            py::arg("max_distance") = g.max_distance,
            "Geodesic distance from the nearest source by fast marching on the chart grids "
            "(`rectatlas geodesics`). sources: input vertex indices; points: (s, 3) positions, "
            "each taken to its closest surface point. Field.vertices: the distance at every "
            "output vertex; Field.image: over the atlas.");
  const pde::ReactionDiffusionOptions r;
  atlas.def("reaction_diffusion", &reaction_diffusion, py::arg("model") = "turing", py::kw_only(),
            py::arg("steps") = r.steps, py::arg("dt") = r.dt, py::arg("length") = r.length,
            py::arg("implicit") = false, py::arg("mass_scaling") = r.mass_scaling,
            py::arg("seed") = r.seed, py::arg("progress") = py::none(),
            "Turing spots or Gray-Scott stripes grown on the chart grids (`rectatlas "
            "reaction-diffusion`). steps 0: the model's default; dt 0 and length 0: chosen as "
            "the CLI does. Field.image, image_b: the two species over the atlas; "
            "Field.vertices: the first at every output vertex.");
}

}  // namespace rectatlas::python
