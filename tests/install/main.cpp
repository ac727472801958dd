#include <rectatlas/shapes.h>
#include <rectatlas/topology.h>

#include <cstdio>

// Exits 0 only when the installed library links and computes the known genus of a torus.
int main() {
  const auto mesh = rectatlas::shapes::torus(16, 8);
  const long genus = rectatlas::mesh::topology(mesh).genus;
  std::printf("installed rectatlas: torus genus %ld\n", genus);
  return genus == 1 ? 0 : 1;
}
