#pragma once
// The fluid command's forces: jets from --jet strings or a --forces JSON file, and the default
// set that makes a lively flow when none is given (docs/pde.md, "Fluids: the command").
//
// Positions are in mesh units (or an input vertex); strengths, radii and speeds in units of the
// mesh's bounding-box diagonal D (accelerations D/s², radii D, speeds D/s), so that one set
// suits meshes of any size.

#include <rectatlas/pde/fluid.h>

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rectatlas::cli {

struct FluidForces {
  std::vector<pde::Jet> jets;  //!< in mesh units
  int dyes = 0;                //!< 0: as many as the jets name (at least 1)
  double initial_speed = 0.0;  //!< D/s
  bool given = false;          //!< from --jet or --forces (else the default set)
};

//! One --jet: "x,y,z,dx,dy,dz[,strength[,radius[,start[,end[,dye]]]]]", or with "vN" (input
//! vertex N) in place of x,y,z. \throws UsageError naming the jet and what is wrong.
pde::Jet parse_jet(const std::string& text, std::span<const Eigen::Vector3d> vertices,
                   double diagonal);

//! A --forces file: {"jets": [{"position": [x, y, z] | "vertex": N, "direction": [...],
//! "strength", "radius", "start", "end", "dye", "dye_rate"}, …], "dyes", "initial_speed"}.
//! \throws InputError for an unreadable file or one that is not such JSON (file and what).
FluidForces read_forces(const std::string& path, std::span<const Eigen::Vector3d> vertices,
                        double diagonal);

//! Three swirling jets at the surface points farthest out along three fixed directions, each
//! releasing its own dye, starting one after another and stopping at 60% of the run.
FluidForces default_forces(std::span<const Eigen::Vector3d> surface, double diagonal,
                           double run_seconds);

}  // namespace rectatlas::cli
