#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/topology.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <cstdio>

// Exits 0 only when the installed library links, computes the known genus of a torus and makes
// a box into six exact square charts in one call.
int main() {
  const auto mesh = rectatlas::shapes::torus(16, 8);
  const long genus = rectatlas::mesh::topology(mesh).genus;
  const auto box = rectatlas::make_atlas(rectatlas::shapes::cube(1));
  std::printf("installed rectatlas: torus genus %ld, box %zu charts at SE %.3f\n", genus,
              box.charts.rectangles.size(), box.metrics.stretch_efficiency);
  return genus == 1 && box.charts.rectangles.size() == 6 && box.metrics.stretch_efficiency == 1.0
             ? 0
             : 1;
}
