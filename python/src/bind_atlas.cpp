// rectatlas.make_atlas and rectatlas.parametrize: the atlas of arrays, with the CLI's options as
// keyword arguments and its defaults.

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <limits>

#include "atlas_object.h"
#include "bindings.h"
#include "convert.h"

namespace rectatlas::python {
namespace {

// The options of `rectatlas atlas` that the keyword arguments set, in one place so that their
// defaults (default_options()) and the checks below agree with the CLI's.
struct Keywords {
  int resolution;
  double texels_per_unit;
  double stretch_bound;
  double chart_size;
  double smoothness_angle;
  double feature_angle;
  bool fair_borders;
  double fair_turn;
  int relaxation;
  int sweeps;
  int corner_candidates;
  int width_search;
  int gutter;
  bool square;
  bool power_of_two;
  bool allow_rotation;
  double max_aspect;
  bool per_chart_textures;
  py::object refine;
  py::object weld;
  bool strict;
  int threads;
};

template <class T>
void check_range(const char* name, T value, T low, T high) {
  if (!(value >= low && value <= high))
    throw UsageError(fmt::format("{}: {} is not in [{}, {}]", name, value, low, high));
}

cli::AtlasOptions atlas_options(const Keywords& k) {
  cli::AtlasOptions o;
  check_range("resolution", k.resolution, 2, 65536);
  o.chart.resolution = k.resolution;
  if (k.texels_per_unit != 0.0) check_range("texels_per_unit", k.texels_per_unit, 1e-300, 1e300);
  o.chart.texels_per_unit = k.texels_per_unit;
  o.cluster.criteria.stretch_bound = k.stretch_bound;
  o.cluster.max_chart_radius = k.chart_size;
  o.cluster.criteria.smoothness_angle = k.smoothness_angle;
  o.cluster.criteria.feature_angle = k.feature_angle;
  o.chart.fair_borders = k.fair_borders;
  check_range("fair_turn", k.fair_turn, 0.0, 179.0);
  o.chart.fair_min_turn_degrees = k.fair_turn;
  check_range("relaxation", k.relaxation, 0, 100);
  o.chart.embedding.relaxation_iterations = k.relaxation;
  check_range("sweeps", k.sweeps, 0, 10000);
  o.chart.optimization.sweeps = k.sweeps;
  check_range("corner_candidates", k.corner_candidates, 0, 64);
  o.chart.corners.lower_left_candidates = k.corner_candidates;
  check_range("width_search", k.width_search, 0, 1000);
  o.chart.corners.width_search = k.width_search;
  check_range("gutter", k.gutter, 0, 1024);
  o.pack.gutter = k.gutter;
  o.pack.square = k.square;
  o.pack.power_of_two = k.power_of_two;
  o.pack.allow_rotation = k.allow_rotation;
  check_range("max_aspect", k.max_aspect, 1.0, 1e6);
  o.pack.max_aspect = k.max_aspect;
  o.pack.per_chart = k.per_chart_textures;
  if (py::isinstance<py::str>(k.refine)) {
    if (k.refine.cast<std::string>() != "auto")
      throw UsageError("refine: expected \"auto\" or a number in [0, 100], got \"" +
                       k.refine.cast<std::string>() + "\"");
    o.refine = kAutoRefine;
  } else {
    o.refine = k.refine.cast<double>();
    check_range("refine", o.refine, 0.0, 100.0);
  }
  check_range("threads", k.threads, 0, 1024);
  o.chart.threads = o.cluster.threads = k.threads > 0 ? mesh::arena_threads(k.threads) : 0;
  return o;
}

std::shared_ptr<AtlasData> atlas_of(const py::handle& vertices, const py::handle& faces,
                                    const Keywords& k, const py::object& progress) {
  auto data = std::make_shared<AtlasData>();
  data->options = atlas_options(k);
  const mesh::RepairOptions repair = repair_options(k.weld, k.strict, "");
  data->input = soup_from_arrays(vertices, faces);
  const ProgressHook hook(progress);
  {
    const py::gil_scoped_release release;
    make_atlas_data(*data, repair, hook);
  }
  return data;
}

// xatlas's parametrize(): one output vertex per (vertex, UV) pair, UVs per vertex.
py::tuple parametrize(AtlasData& d) {
  const Provenance& p = provenance(d);
  // Per mesh vertex, the chain of output vertices made of it so far (few: one per chart that
  // holds it), searched for the corner's exact UV.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> first(d.made.charts.mesh.num_vertices(), kNone), next;
  std::vector<std::uint32_t> vmapping, indices;
  std::vector<float> uvs;
  std::vector<Eigen::Vector2d> exact;
  indices.reserve(3 * d.faces.size());
  for (std::size_t f = 0; f < d.faces.size(); ++f)
    for (std::size_t k = 0; k < 3; ++k) {
      const Index v = d.faces[f][k];
      const Eigen::Vector2d& uv = d.uv[f][k];
      std::uint32_t found = first[v];
      while (found != kNone && exact[found] != uv) found = next[found];
      if (found == kNone) {
        found = static_cast<std::uint32_t>(vmapping.size());
        next.push_back(first[v]);
        first[v] = found;
        exact.push_back(uv);
        std::int64_t source = p.vertex_source[v];
        // An inserted vertex maps to the input corner it is nearest to in weight.
        if (source < 0) {
          Eigen::Index corner = 0;
          p.vertex_barycentric[v].maxCoeff(&corner);
          const std::size_t start = d.input.face_start[static_cast<std::size_t>(p.vertex_face[v])];
          source = d.input.face_vertices[start + static_cast<std::size_t>(corner)];
        }
        vmapping.push_back(static_cast<std::uint32_t>(source));
        uvs.insert(uvs.end(), {static_cast<float>(uv.x()), static_cast<float>(uv.y())});
      }
      indices.push_back(found);
    }
  const auto k = static_cast<py::ssize_t>(vmapping.size());
  return py::make_tuple(copy_array(vmapping, {k}),
                        copy_array(indices, {static_cast<py::ssize_t>(d.faces.size()), 3}),
                        copy_array(uvs, {k, 2}));
}

}  // namespace

void bind_atlas(py::module_& m) {
  bind_atlas_class(m);
  const cli::AtlasOptions d;
  // Every keyword, with the C++ default; make_atlas and parametrize take the same ones.
  const auto keywords = [](auto&& fn) {
    return [fn](const py::handle& vertices, const py::handle& faces, int resolution,
                double texels_per_unit, double stretch_bound, double chart_size,
                double smoothness_angle, double feature_angle, bool fair_borders, double fair_turn,
                int relaxation, int sweeps, int corner_candidates, int width_search, int gutter,
                bool square, bool power_of_two, bool allow_rotation, double max_aspect,
                bool per_chart_textures, const py::object& refine, const py::object& weld,
                bool strict, int threads, const py::object& progress) {
      const Keywords k{resolution,
                       texels_per_unit,
                       stretch_bound,
                       chart_size,
                       smoothness_angle,
                       feature_angle,
                       fair_borders,
                       fair_turn,
                       relaxation,
                       sweeps,
                       corner_candidates,
                       width_search,
                       gutter,
                       square,
                       power_of_two,
                       allow_rotation,
                       max_aspect,
                       per_chart_textures,
                       refine,
                       weld,
                       strict,
                       threads};
      return fn(atlas_of(vertices, faces, k, progress));
    };
  };
  const auto args = [&d](const char* name, auto fn, const char* doc, py::module_& module) {
    module.def(
        name, fn, py::arg("vertices"), py::arg("faces"), py::kw_only(),
        py::arg("resolution") = d.chart.resolution,
        py::arg("texels_per_unit") = d.chart.texels_per_unit,
        py::arg("stretch_bound") = d.cluster.criteria.stretch_bound,
        py::arg("chart_size") = d.cluster.max_chart_radius,
        py::arg("smoothness_angle") = d.cluster.criteria.smoothness_angle,
        py::arg("feature_angle") = d.cluster.criteria.feature_angle,
        py::arg("fair_borders") = d.chart.fair_borders,
        py::arg("fair_turn") = d.chart.fair_min_turn_degrees,
        py::arg("relaxation") = d.chart.embedding.relaxation_iterations,
        py::arg("sweeps") = d.chart.optimization.sweeps,
        py::arg("corner_candidates") = d.chart.corners.lower_left_candidates,
        py::arg("width_search") = d.chart.corners.width_search, py::arg("gutter") = d.pack.gutter,
        py::arg("square") = d.pack.square, py::arg("power_of_two") = d.pack.power_of_two,
        py::arg("allow_rotation") = d.pack.allow_rotation,
        py::arg("max_aspect") = d.pack.max_aspect, py::arg("per_chart_textures") = d.pack.per_chart,
        py::arg("refine") = "auto", py::arg("weld") = py::none(), py::arg("strict") = false,
        py::arg("threads") = 0, py::arg("progress") = py::none(), doc);
  };
  args("make_atlas", keywords([](const std::shared_ptr<AtlasData>& a) { return a; }),
       "Cuts the mesh into rectangular charts, parameterizes them with texel-exact borders and "
       "packs them (`rectatlas atlas`, with its options and defaults). vertices: (n, 3) float32 "
       "or float64; faces: (m, 3) integer, C-contiguous. The mesh is repaired as the CLI "
       "repairs a file. progress(stage, fraction) is called between stages; raising from it, "
       "or Ctrl-C, stops the call there. Raises UsageError, InputError or MethodError.",
       m);
  args("parametrize", keywords([](const std::shared_ptr<AtlasData>& a) { return parametrize(*a); }),
       "xatlas's parametrize(): returns (vmapping, indices, uvs): vmapping (k,) uint32, the input "
       "vertex of each output vertex; indices (m', 3) uint32 into the output vertices; uvs "
       "(k, 2) float32 in [0, 1]. A vertex is split where charts meet. Unlike xatlas, rectatlas "
       "inserts vertices on edges where a chart border crosses a face (and bisects the long "
       "edges of a coarse mesh), so m' >= m: an inserted vertex maps to the nearest input "
       "vertex of its face; make_atlas() gives its exact position and input face.",
       m);
}

}  // namespace rectatlas::python
