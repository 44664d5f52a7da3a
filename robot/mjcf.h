// sim::Model -> MuJoCo MJCF text, so that MuJoCo can serve as an independent reference.
// The library writes text only: it does not depend on MuJoCo (tests and tools load the text).
#pragma once
#include <string>
#include <vector>

#include "sim/model.h"

namespace robot {

// MuJoCo's <option integrator>: semi-implicit Euler (MuJoCo's default) or 4th-order Runge-Kutta
enum class MjcfIntegrator { Euler, RK4 };

// "Euler" | "RK4" (MuJoCo's spelling) -> enum; anything else throws std::invalid_argument
MjcfIntegrator parse_mjcf_integrator(const std::string& name);
const char* mjcf_integrator_name(MjcfIntegrator integrator);

// an optional static terrain written as a MuJoCo <hfield> (a placeholder for the terrain export):
// ncol samples along world x, nrow along world y, row 0 at the lowest y, spacing apart,
// centred at (center_x, center_y); height in metres, world z, row-major (nrow x ncol).
// MuJoCo 2.2.2 has no inline elevation attribute: the file declares the grid and its scale, and
// the caller copies mjcf_hfield_data() into mjModel::hfield_data after loading.
struct MjcfHeightfield {
  int nrow = 0;
  int ncol = 0;
  double spacing = 0.1;
  double center_x = 0.0;
  double center_y = 0.0;
  std::vector<double> height;
};

// the samples normalized to [0, 1] as MuJoCo's hfield_data wants them (nrow x ncol, row 0 = lowest y)
std::vector<float> mjcf_hfield_data(const MjcfHeightfield& heightfield);

struct MjcfOptions {
  double timestep = 0.005;                         // <option timestep>, s (Herd's physics dt)
  MjcfIntegrator integrator = MjcfIntegrator::Euler;
  bool contacts = true;                            // false: <flag contact="disable"/>
  bool joint_limits = true;                        // false: <flag limit="disable"/> (ranges kept)
  bool self_collision = false;                     // robot geoms collide with each other
  bool floor = false;                              // a ground plane at z = 0
  bool heightfield_enabled = false;                // write `heightfield` as a static hfield geom
  MjcfHeightfield heightfield;
  // for rendering only (no effect on the physics): a skybox, a checker material "herd_ground" on
  // the terrain and floor (1 m squares, world-aligned) and a directional light "herd_sun"
  bool visual = false;
};

// The MJCF of `model`: a free joint on the base, nested bodies with pos/quat, <inertial> with the
// CoM, mass, principal inertia and axes (diagonalized here in double precision: MuJoCo's own
// fullinertia diagonalization is accurate to ~1e-9 only) and every compiler setting that makes
// MuJoCo keep the given masses and inertias (no inertia from geoms, no bounds, no balancing, no
// rescaling). Body ids must be in depth-first order of the tree (MuJoCo's numbering; a URDF loader's
// natural order), so that MuJoCo's qpos/qvel are Herd's q/v index for index; else it throws.
// hinge/slide joints (limited only where the model says so; no armature, damping or friction
// loss), the collision primitives, gravity from the model. Numbers carry 17 significant digits.
// Throws std::invalid_argument naming the option or model element when a value is invalid.
std::string to_mjcf(const sim::Model& model, const MjcfOptions& options = {});

}  // namespace robot
