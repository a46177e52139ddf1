// The spheres of a scene: a random packing (setup/packing.hpp) or a sphere file (io/sphere_files),
// checked against the scene (count, radius under shear, overlaps), with their initial
// velocities. The set-up room between reading a scene (io/) and running it (sim/).
#pragma once
#include "core/spheres.hpp"
#include "io/scene.hpp"

namespace sphlub {

// Builds the spheres of a scene (packing or file), checks them, sets initial velocities.
Spheres build_spheres(const Scene& scene);
// The spheres' mass density the scene gives (from spheres.stokes under shear, else
// spheres.density), in eta0^2/(F0 a^2).
double sphere_density(const Scene& scene);
// The number of spheres a packing scene (spheres.source = "packing") holds: spheres.n, or the
// count for spheres.phi in the box. Throws InputError when it is beyond what a packing may hold.
long packed_sphere_count(const Scene& scene);

}  // namespace sphlub
