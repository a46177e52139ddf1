// Properties of the effects and the integrator: Newton's third law, rigid motion gives no
// lubrication force, F = -dU/ds, finite forces at contact, implicit updates conserve momentum and
// never add energy, the implicit impulse tends to the explicit force for small steps.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "core/constants.hpp"
#include "effects/lubrication.hpp"
#include "effects/repulsion.hpp"
#include "effects/rheology.hpp"
#include "integrators/global_implicit.hpp"
#include "integrators/integrator.hpp"
#include "observables/rheometry.hpp"
#include "reference/pair_implicit_oracle.hpp"

using namespace sphlub;

namespace {

struct Config {
  Geometry geo;
  Spheres s;
  std::vector<IndexPair> pairs;
};

// A few random pairs at small gaps in a periodic box, with random velocities and spins.
// A 30 a box, periodic, or with walls at z = 0 and 30 moving at -+0.7.
Config empty_config(bool walls) {
  Config c;
  c.geo.box.length = Vec3(30, 30, 30);
  if (walls) {
    c.geo.box.periodic = {true, true, false};
    c.geo.walls.enabled = true;
    c.geo.walls.speed = 0.7;
  }
  return c;
}

Config random_config(std::uint64_t seed, bool walls) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Config c = empty_config(walls);
  for (int p = 0; p < 6; ++p) {
    const Vec3 centre(4.0 + 4.0 * p, 15.0 + 3.0 * u(rng), p % 2 ? 1.3 : 28.6);
    Vec3 n(u(rng), u(rng), u(rng));
    n.normalize();
    const double gap = std::pow(10.0, -3.5 + 3.0 * (0.5 + 0.5 * u(rng)));
    const double ai = 1.0, aj = p == 5 ? 0.7 : 1.0;
    c.s.add(centre, ai, 0.5, Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)));
    c.s.add(centre + (ai + aj + gap) * n, aj, 0.5, Vec3(u(rng), u(rng), u(rng)),
            Vec3(u(rng), u(rng), u(rng)));
    c.pairs.push_back({2 * p, 2 * p + 1});
  }
  return c;
}

// Every sphere's force and torque, both wall forces (and the virial if `virial`) of `got` within
// rel (1 + |want|) of `want`.
void expect_components_near(const ForceComponent& got, const ForceComponent& want, double rel,
                            const std::string& what, bool virial) {
  for (std::size_t i = 0; i < want.force.size(); ++i) {
    EXPECT_LT((got.force[i] - want.force[i]).norm(), rel * (1.0 + want.force[i].norm()))
        << what << " sphere " << i;
    EXPECT_LT((got.torque[i] - want.torque[i]).norm(), rel * (1.0 + want.torque[i].norm()))
        << what << " sphere " << i;
  }
  for (int w = 0; w < 2; ++w)
    EXPECT_LT((got.wall_force[w] - want.wall_force[w]).norm(),
              rel * (1.0 + want.wall_force[w].norm()))
        << what << " wall " << w;
  if (virial) {
    EXPECT_LT((got.virial - want.virial).norm(), rel * (1.0 + want.virial.norm())) << what;
  }
}

Lubrication make_lub(const std::string& model, const std::string& form = "full") {
  LubricationParams p;
  p.model = model;
  p.form = form;
  p.h_cut = 0.5;
  p.h_min = 1e-4;
  return Lubrication(p, SolventRheology());
}

}  // namespace

TEST(Lubrication, NewtonThirdLawAndWallBalance) {
  for (const char* model : {"squeeze", "squeeze+log", "translational", "ball_melrose"}) {
    for (bool walls : {false, true}) {
      Config c = random_config(3, walls);
      ForceComponent fc;
      fc.reset(c.s.size());
      make_lub(model).compute(c.geo, c.s, c.pairs, fc);
      Vec3 sum = fc.wall_force[0] + fc.wall_force[1], scale = Vec3::Zero();
      for (const Vec3& f : fc.force) {
        sum += f;
        scale += f.cwiseAbs();
      }
      EXPECT_LT(sum.norm(), 1e-13 * scale.norm()) << model;
    }
  }
}

TEST(Lubrication, RigidMotionGivesNoForce) {
  // rigid translation: no relative velocity, exactly no force
  Config c = random_config(5, false);
  const Vec3 V(0.3, -0.2, 0.5), W(0.1, 0.4, -0.3);
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    c.s.v[i] = V;
    c.s.omega[i] = Vec3::Zero();
  }
  Lubrication lub = make_lub("ball_melrose");
  ForceComponent fc;
  fc.reset(c.s.size());
  lub.compute(c.geo, c.s, c.pairs, fc);
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    EXPECT_EQ(fc.force[i].norm(), 0.0) << i;
    EXPECT_EQ(fc.torque[i].norm(), 0.0) << i;
  }
  // rigid rotation of each pair: the contact points of the two surfaces are a gap h apart, so the
  // relative surface velocity is h (W x n) and the force is a_sh h |W x n| (Ball & Melrose form)
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    const Vec3 ctr = c.s.x[i - i % 2];
    c.s.v[i] = V + W.cross(c.s.x[i] - ctr);
    c.s.omega[i] = W;
  }
  fc.reset(c.s.size());
  lub.compute(c.geo, c.s, c.pairs, fc);
  for (const IndexPair& p : c.pairs) {
    const Vec3 d = c.s.x[p.i] - c.s.x[p.j];
    const double h = d.norm() - c.s.radius[p.i] - c.s.radius[p.j];
    const Vec3 n = d.normalized();
    const double bound =
        lub.pair_coefficients(h, c.s.radius[p.i], c.s.radius[p.j]).sh * h * W.cross(n).norm();
    EXPECT_NEAR(fc.force[p.i].norm(), bound, 1e-9 * (1.0 + bound)) << p.i;
  }
}

// The group's translational form (physics.md 3.1, "JNNFM Eq. 5"), equal spheres: F_i =
// -6 pi eta [(a^2/4)/h + (9a/40) ln(a/h)] (e.v) e - 6 pi eta (a/6) ln(a/h) [v - (e.v) e] with v the
// centre-velocity difference; spins enter nowhere and no torque results. One sweep over disjoint
// pairs is the exact backward Euler of each pair: v_n / (1 + A), v_t / (1 + B).
TEST(Lubrication, TranslationalIsTheGroupsCentreVelocityForm) {
  Config c = random_config(23, false);
  for (std::size_t i = 0; i < c.s.size(); ++i) c.s.omega[i] = Vec3(0.7, -1.3, 2.1) * (i + 1.0);
  Lubrication lub = make_lub("translational");
  EXPECT_FALSE(lub.uses_rotation());
  ForceComponent fc;
  fc.reset(c.s.size());
  lub.compute(c.geo, c.s, c.pairs, fc);
  int checked = 0;
  for (const IndexPair& p : c.pairs) {
    const double a = c.s.radius[p.i];
    if (a != c.s.radius[p.j]) continue;
    const Vec3 d = c.geo.box.min_image(c.s.x[p.i] - c.s.x[p.j]);
    const double h = d.norm() - 2.0 * a;
    if (!(h < 0.5)) continue;
    const double hf = std::max(h, 1e-4);
    const Vec3 e = d.normalized(), v = c.s.v[p.i] - c.s.v[p.j];
    const double L = std::max(0.0, std::log(a / hf));
    const Vec3 vn = e.dot(v) * e;
    const Vec3 ref = -6.0 * kPi * ((a * a / 4.0) / hf + (9.0 * a / 40.0) * L) * vn -
                     6.0 * kPi * (a / 6.0) * L * (v - vn);
    EXPECT_LT((fc.force[p.i] - ref).norm(), 1e-12 * ref.norm()) << p.i;
    EXPECT_EQ(fc.torque[p.i].norm(), 0.0);
    ++checked;
  }
  EXPECT_GT(checked, 0);
  for (double dt : {1e-3, 1.0, 1e3}) {
    Spheres s = c.s;
    lub.prepare(c.geo, s, c.pairs);
    ForceComponent f2;
    f2.reset(s.size());
    lub.sweep(c.geo, s, dt, dt, f2);
    for (const IndexPair& p : c.pairs) {
      const Vec3 d = c.geo.box.min_image(c.s.x[p.i] - c.s.x[p.j]);
      const double ai = c.s.radius[p.i], aj = c.s.radius[p.j];
      const PairCoefficients k = lub.pair_coefficients(d.norm() - ai - aj, ai, aj);
      const double mr = c.s.mass[p.i] * c.s.mass[p.j] / (c.s.mass[p.i] + c.s.mass[p.j]);
      const Vec3 e = d.normalized(), v = c.s.v[p.i] - c.s.v[p.j], vn = e.dot(v) * e;
      const Vec3 ref = vn / (1.0 + dt * k.sq / mr) + (v - vn) / (1.0 + dt * k.sh / mr);
      EXPECT_LT((s.v[p.i] - s.v[p.j] - ref).norm(), 1e-12 * (1.0 + v.norm())) << dt;
      EXPECT_EQ((s.omega[p.i] - c.s.omega[p.i]).norm(), 0.0);
    }
  }
  // correction form: the tangential term only below h_cut / 4, zero at the cut-offs
  Lubrication corr = make_lub("translational", "correction");
  EXPECT_EQ(corr.pair_coefficients(0.2, 1.0, 1.0).sh, 0.0);
  EXPECT_GT(corr.pair_coefficients(0.1, 1.0, 1.0).sh, 0.0);
  EXPECT_EQ(corr.pair_coefficients(0.1, 1.0, 1.0).pu, 0.0);
}

TEST(Lubrication, CorrectionVanishesAtCutoff) {
  Lubrication lub = make_lub("ball_melrose", "correction");
  const PairCoefficients at = lub.pair_coefficients(0.5 - 1e-12, 1.0, 1.0);
  EXPECT_LT(at.sq, 1e-9);
  EXPECT_EQ(lub.pair_coefficients(0.2, 1.0, 1.0).sh, 0.0);  // tangential only below h_cut/4
  EXPECT_GT(lub.pair_coefficients(0.1, 1.0, 1.0).sh, 0.0);
  // full minus correction equals the value at the cut-off
  Lubrication full = make_lub("ball_melrose");
  EXPECT_NEAR(full.pair_coefficients(0.01, 1, 1).sq - lub.pair_coefficients(0.01, 1, 1).sq,
              full.pair_coefficients(0.5 - 1e-15, 1, 1).sq, 1e-9);
}

TEST(Lubrication, ImplicitSweepConservesMomentumAndNeverAddsEnergy) {
  for (const char* model : {"squeeze", "squeeze+log", "translational", "ball_melrose"}) {
    for (double dt : {1e-6, 1e-3, 1.0, 1e3}) {
      Config c = random_config(11, false);
      Lubrication lub = make_lub(model);
      lub.prepare(c.geo, c.s, c.pairs);
      const Vec3 p0 = total_momentum(c.s);
      const double e0 = kinetic_energy(c.s);
      ForceComponent fc;
      fc.reset(c.s.size());
      lub.sweep(c.geo, c.s, dt, dt, fc);
      EXPECT_LT((total_momentum(c.s) - p0).norm(), 1e-13 * (1.0 + p0.norm())) << model << dt;
      EXPECT_LE(kinetic_energy(c.s), e0 * (1.0 + 1e-14)) << model << dt;
      for (const Vec3& v : c.s.v) EXPECT_TRUE(v.allFinite());
    }
  }
}

// reference/pair_implicit_oracle's backward Euler of pair p of `before` over dt (Ball-Melrose),
// with the pair's coefficients in k.
PairVelocities oracle_pair(const Lubrication& lub, const Geometry& geo, const Spheres& before,
                           IndexPair p, double dt, PairCoefficients& k) {
  const Vec3 d = geo.box.min_image(before.x[p.i] - before.x[p.j]);
  const double ai = before.radius[p.i], aj = before.radius[p.j];
  k = lub.pair_coefficients(d.norm() - ai - aj, ai, aj);
  return ball_melrose_backward_euler(
      before.mass[p.i], before.mass[p.j], before.inertia[p.i], before.inertia[p.j], ai, aj,
      d.normalized(), k.sq, k.sh, k.pu, dt,
      {before.v[p.i], before.omega[p.i], before.v[p.j], before.omega[p.j]});
}

// The closed-form Ball-Melrose pair update equals the direct 12 x 12 backward-Euler solve of
// reference/pair_implicit_oracle (the pairs of random_config are disjoint, so one sweep is one
// exact pair solve each), for unequal radii too and from tiny to huge steps.
TEST(Lubrication, BallMelroseSweepEqualsDirectOracle) {
  for (double dt : {1e-6, 1e-3, 1.0, 1e3}) {
    Config c = random_config(17, false);
    const Spheres before = c.s;
    Lubrication lub = make_lub("ball_melrose");
    lub.prepare(c.geo, c.s, c.pairs);
    ForceComponent fc;
    fc.reset(c.s.size());
    lub.sweep(c.geo, c.s, dt, dt, fc);
    for (const IndexPair& p : c.pairs) {
      const double ai = before.radius[p.i], aj = before.radius[p.j];
      PairCoefficients k;
      const PairVelocities ref = oracle_pair(lub, c.geo, before, p, dt, k);
      // The oracle's LU solve of M + dt R loses digits with its condition number, ~ 1 + dt
      // |R| / min(m, I): the tolerance is a few hundred eps times that.
      const double r_norm = (k.sq + k.sh + k.pu) * 4.0 * std::max({1.0, ai * ai, aj * aj});
      const double m_min =
          std::min({before.mass[p.i], before.mass[p.j], before.inertia[p.i], before.inertia[p.j]});
      const double tol = 300.0 * 2.2e-16 * (1.0 + dt * r_norm / m_min);
      const double scale = 1.0 + before.v[p.i].norm() + before.omega[p.i].norm() +
                           before.v[p.j].norm() + before.omega[p.j].norm();
      EXPECT_LT((c.s.v[p.i] - ref.vi).norm(), tol * scale) << dt;
      EXPECT_LT((c.s.omega[p.i] - ref.wi).norm(), tol * scale) << dt;
      EXPECT_LT((c.s.v[p.j] - ref.vj).norm(), tol * scale) << dt;
      EXPECT_LT((c.s.omega[p.j] - ref.wj).norm(), tol * scale) << dt;
    }
  }
}

// --- integrator.type = "global_implicit" (integrators/global_implicit.hpp) ---

// A chain of touching spheres (small random gaps), so every sphere is coupled to the next: the
// global solve has to carry the coupling along, as a dense suspension's clusters do.
Config chain_config(std::uint64_t seed, bool walls, int n = 8) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Config c = empty_config(walls);
  Vec3 x(3.0, 15.0, 1.2);
  for (int k = 0; k < n; ++k) {
    const double a = k % 3 == 2 ? 0.7 : 1.0;
    c.s.add(x, a, 0.5, Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)));
    const double next = k % 3 == 1 ? 0.7 : 1.0;
    Vec3 dir(1.0, 0.3 * u(rng), 0.3 * u(rng) + (walls && k > n / 2 ? 0.0 : 0.5));
    dir.normalize();
    x += (a + next + std::pow(10.0, -3.5 + 2.5 * (0.5 + 0.5 * u(rng)))) * dir;
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) c.pairs.push_back({i, j});
  return c;
}

ForceField lubrication_field(const std::string& model) {
  ForceField ff;
  ff.effects.push_back(std::make_shared<Lubrication>(make_lub(model)));
  return ff;
}

// -R U of every prepared contact reproduces compute()'s forces, torques, wall forces and virial:
// the linear resistance is the same physics, term by term.
TEST(GlobalImplicit, LinearResistanceIsTheForceLaw) {
  for (const char* model : {"squeeze", "squeeze+log", "translational", "ball_melrose"}) {
    for (bool walls : {false, true}) {
      Config c = chain_config(21, walls);
      Lubrication lub = make_lub(model);
      ForceComponent fc;
      fc.reset(c.s.size());
      lub.compute(c.geo, c.s, c.pairs, fc);
      lub.prepare(c.geo, c.s, c.pairs);
      std::vector<LinearResistance> rs;
      lub.linear_resistance(c.geo, c.s, rs);
      ForceComponent lin;
      lin.reset(c.s.size());
      for (const LinearResistance& r : rs) {
        Eigen::Matrix<double, 12, 1> U = Eigen::Matrix<double, 12, 1>::Zero();
        U << c.s.v[r.i], c.s.omega[r.i], (r.wall ? r.wall_velocity : c.s.v[r.j]),
            (r.wall ? Vec3::Zero() : c.s.omega[r.j]);
        const Eigen::Matrix<double, 12, 1> f = -(r.R * U);
        EXPECT_LT((r.R - r.R.transpose()).norm(), 1e-14 * r.R.norm());  // symmetric
        using Mat12 = Eigen::Matrix<double, 12, 12>;
        const double lambda_min =
            Eigen::SelfAdjointEigenSolver<Mat12>(r.R).eigenvalues().minCoeff();
        EXPECT_GE(lambda_min, -1e-12 * r.R.norm());  // positive semi-definite
        lin.force[r.i] += f.segment<3>(0);
        lin.torque[r.i] += f.segment<3>(3);
        if (r.wall) {
          lin.wall_force[r.j] -= f.segment<3>(0);
        } else {
          lin.force[r.j] += f.segment<3>(6);
          lin.torque[r.j] += f.segment<3>(9);
        }
        lin.virial += r.d * f.segment<3>(0).transpose();
      }
      expect_components_near(lin, fc, 1e-12, model, true);
    }
  }
}

// On disjoint pairs the global system is one 12 x 12 backward-Euler system per pair: the solve
// equals reference/pair_implicit_oracle. The solve stops at the backward error tol, so its
// velocity error is at most about 2 cond(A) tol |U| with cond(A) <= (m_max + dt |R|) / m_min; the
// oracle's own LU error adds the bound of BallMelroseSweepEqualsDirectOracle.
TEST(GlobalImplicit, DisjointPairsEqualTheDirectOracle) {
  const double tol = 1e-14;
  for (double dt : {1e-6, 1e-3, 1.0}) {
    Config c = random_config(17, false);
    const Spheres before = c.s;
    ForceField ff = lubrication_field("ball_melrose");
    const auto& lub = static_cast<const Lubrication&>(*ff.effects[0]);
    GlobalImplicitWorkspace ws;
    std::vector<ForceComponent> out(1);
    const GlobalSolveStats st =
        global_implicit_update(c.geo, c.s, ff, c.pairs, dt, {}, {}, tol, ws, out);
    EXPECT_TRUE(st.ok) << st.residual;
    EXPECT_EQ(st.contacts, 6);
    double u2 = 0.0, m_max = 0.0, m_min = 1e300, r_max = 0.0;
    for (std::size_t i = 0; i < before.size(); ++i) {
      u2 += before.v[i].squaredNorm() + before.omega[i].squaredNorm();
      m_max = std::max({m_max, before.mass[i], before.inertia[i]});
      m_min = std::min({m_min, before.mass[i], before.inertia[i]});
    }
    for (const IndexPair& p : c.pairs) {
      const Vec3 d = c.geo.box.min_image(before.x[p.i] - before.x[p.j]);
      const double ai = before.radius[p.i], aj = before.radius[p.j];
      const PairCoefficients k = lub.pair_coefficients(d.norm() - ai - aj, ai, aj);
      r_max = std::max(r_max, (k.sq + k.sh + k.pu) * 4.0 * std::max({1.0, ai * ai, aj * aj}));
    }
    const double cond = (m_max + dt * r_max) / m_min;
    for (const IndexPair& p : c.pairs) {
      PairCoefficients k;
      const PairVelocities ref = oracle_pair(lub, c.geo, before, p, dt, k);
      const double bound =
          2.0 * cond * tol * std::sqrt(u2) + 300.0 * 2.2e-16 * cond * (1.0 + std::sqrt(u2));
      EXPECT_LT((c.s.v[p.i] - ref.vi).norm(), bound) << dt;
      EXPECT_LT((c.s.omega[p.i] - ref.wi).norm(), bound) << dt;
      EXPECT_LT((c.s.v[p.j] - ref.vj).norm(), bound) << dt;
      EXPECT_LT((c.s.omega[p.j] - ref.wj).norm(), bound) << dt;
    }
  }
}

// Coupled chains, no walls: total momentum changes by the residual alone, |dP| <= sqrt(n) tol
// |b| (each pair's forces cancel), and backward Euler of M dU/dt = -R U with R >= 0 never adds
// kinetic energy (|U'|_M <= |U|_M), up to the same residual.
TEST(GlobalImplicit, ConservesMomentumAndNeverAddsEnergy) {
  const double tol = 1e-12;
  for (const char* model : {"squeeze", "translational", "ball_melrose"}) {
    for (double dt : {1e-6, 1e-3, 1.0, 1e3}) {
      Config c = chain_config(23, false, 10);
      ForceField ff = lubrication_field(model);
      const Vec3 p0 = total_momentum(c.s);
      const double e0 = kinetic_energy(c.s);
      double b2 = 0.0;  // |b| = |M U|
      for (std::size_t i = 0; i < c.s.size(); ++i)
        b2 +=
            (c.s.mass[i] * c.s.v[i]).squaredNorm() + (c.s.inertia[i] * c.s.omega[i]).squaredNorm();
      GlobalImplicitWorkspace ws;
      std::vector<ForceComponent> out(1);
      const GlobalSolveStats st =
          global_implicit_update(c.geo, c.s, ff, c.pairs, dt, {}, {}, tol, ws, out);
      EXPECT_TRUE(st.ok) << model << " " << dt << " " << st.residual;
      EXPECT_GE(st.contacts, 9);
      // the true residual r = b - A U' it reports: dP = -sum_i r_v,i (round-off aside)
      const double dp_bound = std::sqrt(static_cast<double>(c.s.size())) * st.residual_norm;
      (void)b2;
      EXPECT_LE(st.residual, tol);
      EXPECT_LT((total_momentum(c.s) - p0).norm(), 2.0 * dp_bound + 1e-14 * (1.0 + p0.norm()))
          << model << " " << dt;
      EXPECT_LE(kinetic_energy(c.s), e0 * (1.0 + 1e-9)) << model << " " << dt;
      // the forces it reports balance too
      Vec3 sum = Vec3::Zero();
      for (const Vec3& f : out[0].force) sum += f;
      EXPECT_LT(sum.norm() * dt, 2.0 * dp_bound + 1e-14 * (1.0 + p0.norm())) << model << " " << dt;
    }
  }
}

// For a step much shorter than m / R, the mean force of the step is the explicit force law at
// the start (the global solve's O(dt R / m) correction is 1e-4 relative at most here).
TEST(GlobalImplicit, SmallStepForceMatchesExplicit) {
  for (const char* model : {"squeeze", "translational", "ball_melrose"}) {
    for (bool walls : {false, true}) {
      Config c = chain_config(13, walls);
      Lubrication lub = make_lub(model);
      ForceComponent exp_f;
      exp_f.reset(c.s.size());
      lub.compute(c.geo, c.s, c.pairs, exp_f);
      ForceField ff = lubrication_field(model);
      GlobalImplicitWorkspace ws;
      std::vector<ForceComponent> out(1);
      Spheres s2 = c.s;
      global_implicit_update(c.geo, s2, ff, c.pairs, 1e-10, {}, {}, 1e-14, ws, out);
      expect_components_near(out[0], exp_f, 1e-4, model, false);
    }
  }
}

// Pairs pushed together by a held force F = 1 from rest: backward Euler gives the relative
// normal velocity -dt / (m_r + dt zeta) exactly, which tends to the overdamped approach speed
// -1 / zeta (zeta = a_sq(h)) whatever dt zeta / m_r (up to 1e8 here): the force enters the
// right-hand side, so the stiff limit is right.
TEST(GlobalImplicit, OverdampedApproachUnderAForce) {
  for (double dt : {1e-3, 1.0, 1e3}) {
    Config c = random_config(29, false);
    for (std::size_t i = 0; i < c.s.size(); ++i) {
      c.s.v[i].setZero();
      c.s.omega[i].setZero();
    }
    std::vector<Vec3> kf(c.s.size(), Vec3::Zero()), kt(c.s.size(), Vec3::Zero());
    for (const IndexPair& p : c.pairs) {
      const Vec3 n = c.geo.box.min_image(c.s.x[p.i] - c.s.x[p.j]).normalized();
      kf[p.i] = -n;  // push i towards j with F = 1
      kf[p.j] = n;
    }
    ForceField ff = lubrication_field("squeeze");
    const auto& lub = static_cast<const Lubrication&>(*ff.effects[0]);
    GlobalImplicitWorkspace ws;
    std::vector<ForceComponent> out(1);
    Spheres s = c.s;
    global_implicit_update(c.geo, s, ff, c.pairs, dt, kf, kt, 1e-14, ws, out);
    for (const IndexPair& p : c.pairs) {
      const Vec3 d = c.geo.box.min_image(c.s.x[p.i] - c.s.x[p.j]);
      const double ai = c.s.radius[p.i], aj = c.s.radius[p.j];
      const double zeta = lub.pair_coefficients(d.norm() - ai - aj, ai, aj).sq;
      const double mr = c.s.mass[p.i] * c.s.mass[p.j] / (c.s.mass[p.i] + c.s.mass[p.j]);
      // backward Euler of m_r dv/dt = -F - zeta v from rest: v = -F dt / (m_r + dt zeta)
      const double vn = (s.v[p.i] - s.v[p.j]).dot(d.normalized());
      // the pair alone: m_r dv_rel/dt = -1 - zeta v_rel (F_rel = F_i/m_i - F_j/m_j, times m_r)
      const double f_rel = -mr * (1.0 / c.s.mass[p.i] + 1.0 / c.s.mass[p.j]);
      const double v_be = f_rel * dt / (mr + dt * zeta);
      EXPECT_NEAR(vn, v_be, 1e-9 * std::abs(v_be)) << dt;
      // and the overdamped limit, to m_r / (m_r + dt zeta)
      EXPECT_NEAR(vn, f_rel / zeta, 1.01 * mr / (mr + dt * zeta) * std::abs(f_rel / zeta)) << dt;
    }
  }
}

TEST(Lubrication, SmallStepImpulseMatchesExplicitForce) {
  for (const char* model : {"squeeze", "translational", "ball_melrose"}) {
    for (bool walls : {false, true}) {
      Config c = random_config(13, walls);
      Lubrication lub = make_lub(model);
      ForceComponent exp_f, imp_f;
      exp_f.reset(c.s.size());
      imp_f.reset(c.s.size());
      lub.compute(c.geo, c.s, c.pairs, exp_f);
      Spheres s2 = c.s;
      lub.prepare(c.geo, s2, c.pairs);
      const double dt = 1e-10;
      lub.sweep(c.geo, s2, dt, dt, imp_f);
      expect_components_near(imp_f, exp_f, 1e-4, model, false);
    }
  }
}

TEST(Lubrication, ShearThinningScalesPairForce) {
  SolventParams sp;
  sp.rheology = "power_law_cutoff";
  sp.gdot_c_star = 6.0 * kPi;  // gdot_c = 1 in reduced units
  sp.m = 0.35;
  SolventRheology rh(sp);
  EXPECT_DOUBLE_EQ(rh.viscosity_ratio(0.5), 1.0);
  EXPECT_NEAR(rh.viscosity_ratio(100.0), std::pow(100.0, -0.35), 1e-14);
  sp.rheology = "carreau";
  SolventRheology ca(sp);
  EXPECT_NEAR(ca.viscosity_ratio(1e6), std::pow(1.0 + 1e12, -0.175), 1e-12);
  EXPECT_LT(ca.viscosity_ratio(1.0), 1.0);
}

TEST(Repulsion, ForceIsMinusEnergyDerivativeAndFiniteAtContact) {
  RepulsionParams p;
  Repulsion rep(p);
  for (double s : {3e-5, 1e-4, 1e-3, 5e-3, 1.5e-2}) {
    const double h = 1e-7 * s;
    const double fd = -(rep.energy(s + h) - rep.energy(s - h)) / (2.0 * h);
    EXPECT_NEAR(rep.force(s), fd, 1e-6 * rep.force(s)) << s;
    EXPECT_NEAR(rep.force(s),
                std::exp(-s / p.tau_inv) / (p.tau_inv * (1.0 - std::exp(-s / p.tau_inv))),
                1e-10 * rep.force(s));
  }
  for (double s : {p.s_min, 0.0, -0.5, -2.0}) {
    EXPECT_TRUE(std::isfinite(rep.force(s)));
    EXPECT_DOUBLE_EQ(rep.force(s), rep.force(p.s_min));
  }
  // overlapping spheres: finite forces, equal and opposite
  Geometry geo;
  geo.box.length = Vec3(10, 10, 10);
  Spheres s;
  s.add(Vec3(5, 5, 5), 1.0, 1.0);
  s.add(Vec3(6.5, 5, 5), 1.0, 1.0);
  s.add(Vec3(5, 5, 5), 1.0, 1.0);  // coincident with sphere 0
  ForceComponent fc;
  fc.reset(3);
  rep.compute(geo, s, {{0, 1}, {0, 2}, {1, 2}}, fc);
  for (const Vec3& f : fc.force) EXPECT_TRUE(f.allFinite());
  EXPECT_LT((fc.force[0] + fc.force[1] + fc.force[2]).norm(), 1e-9 * fc.force[1].norm());
}

// Orientation update: n steps about a fixed axis give the rotation by the total angle, as a unit
// quaternion (cos(theta/2), sin(theta/2) axis); a rotated vector matches Rodrigues' formula.
TEST(Orientation, FixedAxisRotationAccumulatesTheAngle) {
  // small steps (Taylor branch) and large ones (trig branch)
  for (const double h : {1e-3, 0.2}) {
    const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
    const double w = 3.7;
    std::array<double, 4> q{1.0, 0.0, 0.0, 0.0};
    const int n = 2000;
    for (int k = 0; k < n; ++k) rotate_orientation(q, w * axis, h);
    const double theta = w * h * n;
    EXPECT_NEAR(q[0], std::cos(0.5 * theta), 1e-12);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(q[c + 1], std::sin(0.5 * theta) * axis[c], 1e-12);
    const Eigen::Quaterniond qe(q[0], q[1], q[2], q[3]);
    const Vec3 v(0.3, 0.1, -0.9);
    const Vec3 rod = v * std::cos(theta) + axis.cross(v) * std::sin(theta) +
                     axis * axis.dot(v) * (1.0 - std::cos(theta));
    EXPECT_LT((qe * v - rod).norm(), 1e-11);
  }
}
