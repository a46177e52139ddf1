// SphFluid's member functions (the class and its physics are described in sph/fluid.hpp),
// instantiated for the built-in kernels at the end of this file.
#include "sph/fluid.hpp"

#include <cstdlib>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sphlub {

namespace fluid_detail {
#ifdef _OPENMP
inline int thread_id() {
  return omp_get_thread_num();
}
inline int team_size() {
  return omp_get_num_threads();
}
inline int max_threads() {
  return omp_get_max_threads();
}
#else
inline int thread_id() {
  return 0;
}
inline int team_size() {
  return 1;
}
inline int max_threads() {
  return 1;
}
#endif
}  // namespace fluid_detail

template <class Kernel>
SphFluid<Kernel>::SphFluid(const FluidParams& p, const Kernel& k, const Box& box, double dx)
    : p_(p),
      sphere_bc_{p.model.sphere_floor_over_dx * dx, p.model.sphere_beta_max,
                 p.model.rigid_extrapolation()},
      k_(k),
      box_(box),
      nb_(k.support(), p.model.skin_over_dx * dx) {
  init_fast_kernel();
}

template <class Kernel>
void SphFluid<Kernel>::restore_neighbors(const std::vector<Vec3>& build_positions) {
  prepare(build_positions.size());
  nb_.update(box_, build_positions, pk_[0].y, 8, true);
  grouped_ = live_ready_ = false;
}

template <class Kernel>
void SphFluid<Kernel>::accelerations(FluidState& s, std::vector<Vec3>& acc) {
  const bool walls = densities(s);
  forces(s, acc, walls);
}

template <class Kernel>
bool SphFluid<Kernel>::densities(FluidState& s) {
  const std::size_t n = s.x.size();
  if (s.v.size() != n || (!s.wall.empty() && s.wall.size() != n) ||
      (!s.sphere.empty() && s.sphere.size() != n)) {
    throw std::invalid_argument(
        "SphFluid: x, v (and wall, sphere, if given) must have equal sizes");
  }
  using clock = std::chrono::steady_clock;
  const clock::time_point t0 = clock::now();
  prepare(n);
  if (nb_.update(box_, s.x, pk_[0].y, 8)) grouped_ = live_ready_ = false;
  const std::vector<std::int32_t>& order = nb_.order();
  const int ni = static_cast<int>(n);

  // particle kinds in slot order: -1 fluid, 0 / 1 wall side, 2 + k boundary of sphere k (only
  // a state with rigid particles takes the grouped force pass that knows them)
  bool walls = false;
  if (!s.wall.empty() || !s.sphere.empty()) {
    type_.resize(n);
    for (std::size_t q = 0; q < n; ++q) {
      const int i = order[q];
      type_[q] = s.is_sphere(i) ? 2 + s.sphere[i] : (s.is_wall(i) ? s.wall[i] : -1);
      walls = walls || type_[q] >= 0;
    }
  }
  // the rows grouped by kind of pair, for the force pass: redone after every list build and
  // whenever a slot's kind changed
  if (walls && fast_ && (!grouped_ || grouped_type_ != type_)) {
    nb_.group_rows(
        kPairGroups,
        [this](std::int32_t q, const std::uint32_t* e, std::int64_t m, std::uint8_t* g) {
          // pair_group without branches: a table by the two particles' classes (fluid, wall,
          // sphere), pairs within one body apart
          const PairGroupTable lut = pair_group_table(type_[q]);
          const std::int32_t a = type_[q];
          for (std::int64_t k = 0; k < m; ++k) {
            const std::int32_t c = type_[FluidNeighbors::slot(e[k])];
            const int cls = static_cast<int>(c >= 0) + static_cast<int>(c >= 2);
            g[k] = (a == c && a >= 0) ? std::uint8_t{kOneBody} : lut.group[cls];
          }
        },
        group_end_);
    grouped_type_ = type_;
    grouped_ = true;
    one_body_density();
  }
  const clock::time_point t1 = clock::now();
  times_.neighbors += std::chrono::duration<double>(t1 - t0).count();
  s.d.resize(n);
  s.p.resize(n);
  // with grouped rows the pairs within one body are left out, their constant sum added
  const bool grouped = walls && fast_;
  fluid_pairs::Rows rows = pair_rows();
  if (grouped) rows.ends = group_end_.data() + static_cast<std::size_t>(kNoPair) * n;
  const double w0 = k_.w(0.0);

  // pass 1: number density; then EOS and the packed p/d^2, 1/d, v
#pragma omp parallel
  {
    const int t = fluid_detail::thread_id(), nt = fluid_detail::team_size();
    const auto [lo, hi] = row_range(t, nt);
    part_[t] = lo;
    if (t == 0) team_ = nt;
    double* b = buf_[t].data();
    std::fill(b + lo, b + ni + 1, 0.0);
    if (fast_) {
      fluid_pairs::density_rows(rows, kc_, lo, hi, b);
    } else {
      density_rows_scalar(lo, hi, b);
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (int q = 0; q < ni; ++q) {
      double d = w0;
      for (int u = 0; u < nt; ++u)
        if (q >= part_[u]) d += buf_[u][q];
      if (grouped) d += one_body_d_[q];
      const int i = order[q];
      const double pr = p_.eos.pressure(p_.mass * d), inv_d = 1.0 / d;
      s.d[i] = d;
      s.p[i] = pr;
      Packed& P = pk_[q];
      P.pd2 = pr * inv_d * inv_d;
      P.inv_d = inv_d;
      P.v[0] = s.v[i][0];
      P.v[1] = s.v[i][1];
      P.v[2] = s.v[i][2];
    }
  }

  times_.density += std::chrono::duration<double>(clock::now() - t1).count();
  return walls;
}

template <class Kernel>
void SphFluid<Kernel>::forces(FluidState& s, std::vector<Vec3>& acc, bool walls) {
  using clock = std::chrono::steady_clock;
  const clock::time_point t0 = clock::now();
  const std::size_t n = s.x.size();
  bodies_ = &s.bodies;
  const std::size_t nbody = s.bodies.size();
  tq_.assign(static_cast<std::size_t>(fluid_detail::max_threads()) * nbody, Vec3::Zero());
  const int ni = static_cast<int>(n);
  const std::vector<std::int32_t>& order = nb_.order();
  const fluid_pairs::Rows rows = pair_rows();
  // with rigid particles: the groups of the rows (fluid.hpp), each in its SIMD pass
  const bool grouped = fast_ && walls;
  auto group_end = [&](int g) { return group_end_.data() + static_cast<std::size_t>(g) * n; };
  fluid_pairs::WallBc wbc;
  fluid_pairs::SphereBc sbc;
  if (grouped) {
    wbc.z[0] = p_.wall_z[0];
    wbc.z[1] = p_.wall_z[1];
    wbc.speed[0] = -p_.wall_speed;
    wbc.speed[1] = p_.wall_speed;
    wbc.beta_max = p_.model.wall_beta_max;
    wbc.floor = 1e-12 * k_.h();
    body_pk_.assign(8 * nbody, 0.0);
    for (std::size_t k = 0; k < nbody; ++k) {
      const FluidBody& b = s.bodies[k];
      double* d = body_pk_.data() + 8 * k;
      d[0] = b.v[0];
      d[1] = b.v[1];
      d[2] = b.v[2];
      d[3] = b.a;
      d[4] = b.w[0];
      d[5] = b.w[1];
      d[6] = b.w[2];
    }
    // the boundary particles' offsets (the passes read no other slot's entry as an offset, so
    // the array is only sized here, not cleared each step)
    body_off_.resize(nbody > 0 ? 4 * (n + 1) : 0, 0.0);
    if (nbody > 0) {
#pragma omp parallel for schedule(static)
      for (int q = 0; q < ni; ++q) {
        if (type_[q] < 2) continue;
        const Vec3 o =
            box_.min_image(Vec3(pk_[q].y[0], pk_[q].y[1], pk_[q].y[2]) - s.bodies[type_[q] - 2].x);
        std::copy(o.data(), o.data() + 3, body_off_.data() + 4 * static_cast<std::size_t>(q));
      }
    }
    sbc.body = body_pk_.data();
    sbc.offset = body_off_.data();
    sbc.floor = sphere_bc_.floor;
    sbc.beta_max = sphere_bc_.beta_max;
    sbc.rigid = sphere_bc_.rigid;
    // per thread: a scratch row, then 4 doubles per sphere (fluid_pairs::sphere_rows)
    tq_simd_.assign(static_cast<std::size_t>(fluid_detail::max_threads()) * 4 * (nbody + 1), 0.0);
  }
  acc.resize(n);
  const sph_terms::ViscousCoefficients vc =
      sph_terms::viscous_coefficients(p_.model.viscous_form(), p_.eta, p_.model.bulk_viscosity);
  const double inv_m = 1.0 / p_.mass;
#pragma omp parallel
  {
    const int t = fluid_detail::thread_id(), nt = fluid_detail::team_size();
    const auto [lo, hi] = row_range(t, nt);
    part_[t] = lo;
    if (t == 0) team_ = nt;
    double* b = buf_[t].data();
    std::fill(b + 4 * static_cast<std::size_t>(lo), b + 4 * (n + 1), 0.0);
    wf_[2 * t] = wf_[2 * t + 1] = Vec3::Zero();
    Vec3* torq = tq_.data() + static_cast<std::size_t>(t) * nbody;
    if (grouped) {
      double wall[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
      double* tq = tq_simd_.data() + static_cast<std::size_t>(t) * 4 * (nbody + 1) + 4;
      // the passes of each group block by block of rows, so that a block's entries and most of
      // its neighbours' data are still in cache for the next group's pass
      // the parts of the rows of each group with force
      const auto part = [&](const std::int64_t* begins, const std::int64_t* ends) {
        fluid_pairs::Rows r = rows;
        r.begins = begins;
        r.ends = ends;
        return r;
      };
      const fluid_pairs::Rows ff = part(nullptr, group_end(kFluidFluid)),
                              fw = part(group_end(kFluidFluid), group_end(kFluidWall)),
                              fs = part(group_end(kFluidWall), group_end(kFluidSphere)),
                              rr = part(group_end(kFluidSphere), group_end(kRigidRigid));
      constexpr int kBlock = 128;
      for (int b0 = lo; b0 < hi; b0 += kBlock) {
        const int b1 = std::min(hi, b0 + kBlock);
        fluid_pairs::force_rows(ff, kc_, vc.a, vc.b, b0, b1, b);
        fluid_pairs::wall_rows(fw, kc_, vc.a, vc.b, type_.data(), wbc, b0, b1, b, wall);
        if (nbody > 0) {  // without spheres the last two groups are empty
          fluid_pairs::sphere_rows(fs, kc_, vc.a, vc.b, type_.data(), sbc, b0, b1, b, tq);
          fluid_pairs::rigid_rows(rr, kc_, vc.a, vc.b, type_.data(), body_off_.data(), b0, b1, b,
                                  wall, tq);
        }
      }
      wf_[2 * t] += Vec3(wall[0], wall[1], wall[2]);
      wf_[2 * t + 1] += Vec3(wall[3], wall[4], wall[5]);
    } else if (fast_) {
      fluid_pairs::force_rows(rows, kc_, vc.a, vc.b, lo, hi, b);
    } else {
      force_rows_scalar(lo, hi, b, walls, vc, wf_[2 * t], wf_[2 * t + 1], torq);
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (int q = 0; q < ni; ++q) {
      double f[3] = {0.0, 0.0, 0.0};
      for (int u = 0; u < nt; ++u)
        if (q >= part_[u]) {
          const double* bu = buf_[u].data() + 4 * static_cast<std::size_t>(q);
          f[0] += bu[0];
          f[1] += bu[1];
          f[2] += bu[2];
        }
      const int i = order[q];
      // rigid particles: zero acceleration; a sphere's boundary particles keep their force
      // in acc until it is summed per sphere below
      acc[i] = (walls && type_[q] >= 2) ? Vec3(f[0], f[1], f[2])
               : (walls && type_[q] >= 0)
                   ? Vec3::Zero()
                   : Vec3(Vec3(f[0], f[1], f[2]) * inv_m + p_.model.body_force);
    }
  }
  if (!s.sphere.empty()) {  // per-sphere sums in slot order (any thread count: same order)
    s.body_force.assign(s.bodies.size(), Vec3::Zero());
    s.body_torque.assign(s.bodies.size(), Vec3::Zero());
    for (int q = 0; q < ni; ++q) {
      if (type_[q] < 2) continue;
      const int i = order[q], k = type_[q] - 2;
      s.body_force[k] += acc[i];
      acc[i] = Vec3::Zero();
    }
    for (int u = 0; u < team_; ++u)  // thread order
      for (std::size_t k = 0; k < nbody; ++k) {
        s.body_torque[k] += tq_[static_cast<std::size_t>(u) * nbody + k];
        if (grouped) {
          const double* d =
              tq_simd_.data() + (static_cast<std::size_t>(u) * (nbody + 1) + k + 1) * 4;
          s.body_torque[k] += Vec3(d[0], d[1], d[2]);
        }
      }
  }
  s.wall_force[0] = s.wall_force[1] = Vec3::Zero();
  for (int u = 0; u < team_; ++u) {  // thread order
    s.wall_force[0] += wf_[2 * u];
    s.wall_force[1] += wf_[2 * u + 1];
  }
  times_.forces += std::chrono::duration<double>(clock::now() - t0).count();
}

template <class Kernel>
void SphFluid<Kernel>::one_body_density() {
  // Once per grouping, by the SIMD density pass over the kOneBody part of each row with the
  // packed positions set to the build's for the while (the same sums whatever the current
  // positions, so a restarted run gets the same); per-thread buffers summed in thread order.
  const std::size_t n = nb_.size();
  const int ni = static_cast<int>(n);
  one_body_d_.assign(n, 0.0);
  std::vector<double> now(3 * n);
  for (std::size_t q = 0; q < n; ++q) {
    std::copy(pk_[q].y, pk_[q].y + 3, now.data() + 3 * q);
    const Vec3 b = nb_.build_position(q);
    std::copy(b.data(), b.data() + 3, pk_[q].y);
  }
  fluid_pairs::Rows rows = pair_rows();
  rows.live = nullptr;  // no live masks from this pass
  rows.live_chunk = nullptr;
  rows.begins = group_end_.data() + static_cast<std::size_t>(kNoPair) * n;
  rows.ends = group_end_.data() + static_cast<std::size_t>(kOneBody) * n;
#pragma omp parallel
  {
    const int t = fluid_detail::thread_id(), nt = fluid_detail::team_size();
    const auto [lo, hi] = row_range(t, nt);
    part_[t] = lo;
    double* buf = buf_[t].data();
    std::fill(buf + lo, buf + ni + 1, 0.0);
    fluid_pairs::density_rows(rows, kc_, lo, hi, buf);
#pragma omp barrier
#pragma omp for schedule(static)
    for (int q = 0; q < ni; ++q)
      for (int u = 0; u < nt; ++u)
        if (q >= part_[u]) one_body_d_[q] += buf_[u][q];
  }
  for (std::size_t q = 0; q < n; ++q)
    std::copy(now.data() + 3 * q, now.data() + 3 * q + 3, pk_[q].y);
}

template <class Kernel>
DtCriteria SphFluid<Kernel>::dt_criteria(double c, double rho, const std::vector<Vec3>& acc) const {
  const double h = k_.h();
  double amax = 0.0;
  for (const Vec3& a : acc) amax = std::max(amax, a.norm());
  return dt_criteria_for(h, c, rho, p_.eta, amax);
}

template <class Kernel>
void SphFluid<Kernel>::step(FluidState& s, std::vector<Vec3>& acc, double dt) {
  kick_drift(s, acc, dt);
  accelerations(s, acc);
  kick(s, acc, dt);
}

template <class Kernel>
void SphFluid<Kernel>::kick_drift(FluidState& s, const std::vector<Vec3>& acc, double dt) const {
  const long n = static_cast<long>(s.x.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    if (s.is_sphere(i)) continue;
    if (s.is_wall(i)) {  // wall particles move rigidly with their wall
      s.v[i] = Vec3(s.wall[i] == 0 ? -p_.wall_speed : p_.wall_speed, 0.0, 0.0);
    } else {
      s.v[i] += 0.5 * dt * acc[i];
    }
    s.x[i] = box_.wrap(s.x[i] + dt * s.v[i]);
  }
}

template <class Kernel>
void SphFluid<Kernel>::kick(FluidState& s, const std::vector<Vec3>& acc, double dt) const {
  const long n = static_cast<long>(s.x.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i)
    if (!s.is_rigid(i)) s.v[i] += 0.5 * dt * acc[i];
}

template <class Kernel>
std::size_t SphFluid<Kernel>::memory_bytes() const {
  std::size_t b =
      sizeof(*this) + nb_.memory_bytes() + pk_.capacity() * sizeof(Packed) +
      type_.capacity() * sizeof(std::int32_t) + part_.capacity() * sizeof(int) +
      grouped_type_.capacity() * sizeof(std::int32_t) +
      group_end_.capacity() * sizeof(std::int64_t) +
      (body_pk_.capacity() + body_off_.capacity() + tq_simd_.capacity() + one_body_d_.capacity()) *
          sizeof(double) +
      live_chunk_.capacity() * sizeof(std::uint32_t) + live_.capacity() +
      (wf_.capacity() + tq_.capacity()) * sizeof(Vec3) +
      buf_.capacity() * sizeof(std::vector<double>);
  for (const auto& v : buf_) b += v.capacity() * sizeof(double);
  return b;
}

template <class Kernel>
void SphFluid<Kernel>::init_fast_kernel() {
  const double h = k_.h();
  if constexpr (std::is_same_v<Kernel, QuinticSpline>) {
    kc_.kind = fluid_pairs::KernelKind::kQuintic;
    kc_.c = 1.0 / (120.0 * kPi * h * h * h);
    kc_.f0 = 120.0 * kc_.c / (h * h);
    fast_ = true;
  } else if constexpr (std::is_same_v<Kernel, WendlandC2>) {
    kc_.kind = fluid_pairs::KernelKind::kWendlandC2;
    kc_.c = 21.0 / (16.0 * kPi * h * h * h);
    kc_.f0 = 5.0 * kc_.c / (h * h);
    fast_ = true;
  }
  kc_.h = h;
  kc_.inv_h = 1.0 / h;
  kc_.support = k_.support();
  // SPHLUB_FLUID_SIMD=0: the scalar loops (the reference the SIMD passes are tested against)
  const char* env = std::getenv("SPHLUB_FLUID_SIMD");
  if (env != nullptr && std::string(env) == "0") fast_ = false;
  if (!fast_) return;
  for (double q : {0.0, 0.4, 1.3, 2.7}) {
    const double r = std::min(q, 0.99 * Kernel::kSupportInH) * h;
    if (std::abs(scalar_w(r) - k_.w(r)) > 1e-12 * k_.w(0.0)) fast_ = false;
  }
}

template <class Kernel>
double SphFluid<Kernel>::scalar_w(double r) const {
  const double q = r * kc_.inv_h;
  if (kc_.kind == fluid_pairs::KernelKind::kQuintic) {
    const double t3 = std::max(3.0 - q, 0.0), t2 = std::max(2.0 - q, 0.0),
                 t1 = std::max(1.0 - q, 0.0);
    return kc_.c * (std::pow(t3, 5) - 6.0 * std::pow(t2, 5) + 15.0 * std::pow(t1, 5));
  }
  const double t = std::max(1.0 - 0.5 * q, 0.0);
  return kc_.c * std::pow(t, 4) * (1.0 + 2.0 * q);
}

template <class Kernel>
void SphFluid<Kernel>::prepare(std::size_t n) {
  if (pk_.size() != n + 1) {
    pk_.assign(n + 1, Packed{{0.0, 0.0, 0.0}, 0.0, {0.0, 0.0, 0.0}, 0.0});
    // the dummy that pads the rows' last SIMD chunk: out of range of everything
    pk_[n].y[0] = pk_[n].y[1] = pk_[n].y[2] = 1e30;
  }
  const int nt = fluid_detail::max_threads();
  if (static_cast<int>(buf_.size()) < nt) buf_.resize(nt);
  for (auto& v : buf_)
    if (v.size() != 4 * (n + 1)) v.assign(4 * (n + 1), 0.0);
  part_.resize(nt + 1);
  wf_.resize(2 * static_cast<std::size_t>(nt));
}

template <class Kernel>
fluid_pairs::Rows SphFluid<Kernel>::pair_rows() {
  fluid_pairs::Rows r;
  r.offsets = nb_.offsets().data();
  r.entries = nb_.entries().data();
  r.shifts = nb_.shifts();
  r.pk = pk_[0].y;
  r.dummy = static_cast<std::int32_t>(nb_.size());
  if (fast_) {
    if (!live_ready_) {  // ceil(row length / lanes) masks per row
      const std::vector<std::int64_t>& off = nb_.offsets();
      const std::int64_t lanes = fluid_pairs::simd_lanes();
      live_chunk_.assign(nb_.size() + 1, 0);
      for (std::size_t q = 0; q < nb_.size(); ++q)
        live_chunk_[q + 1] =
            live_chunk_[q] + static_cast<std::uint32_t>((off[q + 1] - off[q] + lanes - 1) / lanes);
      live_.assign(live_chunk_.back(), 0);
      live_ready_ = true;
    }
    r.live_chunk = live_chunk_.data();
    r.live = live_.data();
  }
  return r;
}

template <class Kernel>
std::pair<int, int> SphFluid<Kernel>::row_range(int t, int nt) const {
  const std::vector<std::int64_t>& off = nb_.offsets();
  const int n = static_cast<int>(nb_.size());
  auto first_row = [&](int u) {
    if (u <= 0) return 0;
    if (u >= nt) return n;
    const std::int64_t target = off[n] / nt * u + (off[n] % nt) * u / nt;
    return static_cast<int>(std::lower_bound(off.begin(), off.begin() + n, target) - off.begin());
  };
  return {first_row(t), first_row(t + 1)};
}

template class SphFluid<QuinticSpline>;
template class SphFluid<WendlandC2>;

}  // namespace sphlub
