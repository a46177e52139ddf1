// The parameters of the SPH fluid, in one place. SphModelParams holds the model's choices as the
// scene's [fluid] table gives them (io/scene.hpp visits them in that table; the solver reads the
// same struct, so a key has one default and one doc). FluidParams is what SphFluid (sph/fluid.hpp)
// is built from: that struct, plus the quantities the set-up derives from the scene (particle
// mass, viscosity, equation of state, wall planes and speed). Formulas: sph/boundary_terms.hpp.
#pragma once
#include <limits>
#include <string>

#include "core/params.hpp"
#include "core/types.hpp"
#include "sph/sph_pressure.hpp"

namespace sphlub {

enum class ViscousForm { kEspanolRevenga, kMorris };

// Keys of the [fluid] table the solver uses as given. Dimensions in reduced units (a, eta0, F0;
// t0 = eta0 a^2 / F0).
struct SphModelParams {
  std::string viscous = "espanol_revenga";
  double bulk_viscosity = 0.0;                 // zeta (Espanol-Revenga form only), eta0
  Vec3 body_force{0.0, 0.0, 0.0};              // acceleration g, a/t0^2
  double wall_beta_max = 1.5;                  // cap of Morris's beta at walls
  double skin_over_dx = 0.3;                   // Verlet skin of the fluid neighbour list / dx
  std::string sphere_extrapolation = "rigid";  // "rigid" | "surface" (boundary_terms.hpp)
  // a cap on spheres (MCF's is 1.5: mcf_colloid_dist_ratio_max 0.5); default none, with the
  // floor below (ARCHITECTURE.md "sphere torque")
  double sphere_beta_max = std::numeric_limits<double>::infinity();
  // floor of the fluid particle's distance d_fs to the sphere surface in beta = 1 + d_cs/d_fs,
  // over dx (0: none): bounds beta by 1 + shell/floor without the slip of the cap
  double sphere_floor_over_dx = 0.5;
  // boundary particles of different spheres, and of a sphere and a wall, interact as fluid
  // particles (MCF pp_interact_cc / pp_interact_cw = T); false: they do not interact at all
  bool sphere_sph_pairs = true;

  ViscousForm viscous_form() const {
    return viscous == "morris" ? ViscousForm::kMorris : ViscousForm::kEspanolRevenga;
  }
  bool rigid_extrapolation() const { return sphere_extrapolation == "rigid"; }

  template <class V>
  void visit(V& v) {
    v.choice("viscous", viscous, {"espanol_revenga", "morris"},
             "viscous force: Espanol & Revenga 2003 (3D) or Morris, Fox & Zhu 1997");
    v.number("bulk_viscosity", bulk_viscosity, "eta0", "bulk viscosity zeta (espanol_revenga)",
             Range::non_negative());
    v.vector3("body_force", body_force, "a/t0^2", "body force per unit mass (acceleration)");
    v.number("wall_beta_max", wall_beta_max, "1",
             "cap of Morris's extrapolation factor beta = 1 + s_wall/s_fluid at walls (inf: none)",
             Range::at_least_or_inf(1.0));
    v.number("skin_over_dx", skin_over_dx, "1", "Verlet skin of the fluid neighbour list over dx",
             Range::non_negative());
    v.choice("sphere_extrapolation", sphere_extrapolation, {"rigid", "surface"},
             "spheres: Morris extrapolation of the deviation from the local rigid-body motion, "
             "or from the surface velocity at the fluid particle's projection (MCF)");
    v.number("sphere_beta_max", sphere_beta_max, "1",
             "spheres: cap of Morris's factor beta = 1 + d_c/d_f (inf: none; MCF: 1.5, a slip "
             "of ~13 % on the drag at a/dx = 4)",
             Range::at_least_or_inf(1.0));
    v.number("sphere_floor_over_dx", sphere_floor_over_dx, "1",
             "spheres: floor of the fluid particle's distance d_f in beta = 1 + d_c/d_f, over dx "
             "(0: none, beta unbounded as d_f -> 0); bounds beta by 1 + shell/floor",
             Range{0.0, 10.0, false, false});
    v.boolean("sphere_sph_pairs", sphere_sph_pairs,
              "spheres: boundary particles of different spheres, and of a sphere and a wall, "
              "interact as fluid particles (MCF pp_interact_cc/cw)");
  }
};

struct FluidParams {
  SphModelParams model;  // as the scene gives it
  // derived by the set-up (sim/fluid_setup.cpp) from the scene
  double mass = 1.0;  // per particle
  EquationOfState eos;
  double eta = 1.0;  // shear viscosity
  // Plane walls normal to z at z = wall_z[0] (moving at -wall_speed e_x) and wall_z[1] (+e_x),
  // represented by wall particles beyond them (FluidState::wall); no-slip: boundary_terms.hpp.
  bool walls = false;
  double wall_z[2] = {0.0, 0.0};
  double wall_speed = 0.0;
};

// A rigid sphere as the fluid sees it: centre, velocity, angular velocity, radius.
struct FluidBody {
  Vec3 x = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();
  double a = 1.0;
  Vec3 surface_velocity(const Vec3& r) const { return v + w.cross(r); }  // at x + r
};

}  // namespace sphlub
