// Body of the SIMD pair passes (fluid_pairs.hpp), included by fluid_pairs.cpp once per
// instruction set inside its own namespace, after it defined: kW (lanes), vd (kW doubles), vm
// (the comparison mask type), bcast, vsqrt, gather_xyz, gather_all, scatter_sub, lane_bits
// (bit l set for the lanes l of a comparison mask that are true), compress (compress_scalar's
// contract).
// Not a header: no include guard on purpose.

inline vd vmax0(vd v) {
  const vd z = {};
  return v > z ? v : z;
}

inline double hsum(vd v) {  // fixed lane order
  double s = v[0];
  for (int l = 1; l < kW; ++l) s += v[l];
  return s;
}

// W(r), zero from the support on (no mask needed).
template <KernelKind K>
inline vd kernel_w(vd r, const KernelCoeffs& kc) {
  const vd q = r * kc.inv_h;
  if constexpr (K == KernelKind::kQuintic) {
    const vd t3 = vmax0(3.0 - q), t2 = vmax0(2.0 - q), t1 = vmax0(1.0 - q);
    const vd s3 = t3 * t3, s2 = t2 * t2, s1 = t1 * t1;
    return kc.c * ((s3 * s3) * t3 - 6.0 * ((s2 * s2) * t2) + 15.0 * ((s1 * s1) * t1));
  } else {
    const vd t = vmax0(1.0 - 0.5 * q), t2 = t * t;
    return kc.c * (t2 * t2) * (1.0 + 2.0 * q);
  }
}

// F(r) = -W'(r)/r from r and 1/r, zero from the support on.
//   quintic: -W' = (5 C/h) [t3^4 - 6 t2^4 + 15 t1^4], t_m = max(m - q, 0): F = that / r; the
//            bracket vanishes as 24 q at q -> 0, so below q = 1e-8 the limit F(0) = 120 C/h^2 is
//            returned instead of the cancelling quotient (as QuinticSpline::f does).
//   Wendland C2: F = 5 C/h^2 t^3, t = max(1 - q/2, 0).
template <KernelKind K>
inline vd kernel_f(vd r, vd rinv, const KernelCoeffs& kc) {
  const vd q = r * kc.inv_h;
  if constexpr (K == KernelKind::kQuintic) {
    const vd t3 = vmax0(3.0 - q), t2 = vmax0(2.0 - q), t1 = vmax0(1.0 - q);
    const vd s3 = t3 * t3, s2 = t2 * t2, s1 = t1 * t1;
    const vd f = (5.0 * kc.c * kc.inv_h) * ((s3 * s3) - 6.0 * (s2 * s2) + 15.0 * (s1 * s1)) * rinv;
    return q < 1e-8 ? bcast(kc.f0) : f;
  } else {
    (void)rinv;
    const vd t = vmax0(1.0 - 0.5 * q);
    return (5.0 * kc.c * kc.inv_h * kc.inv_h) * (t * t * t);
  }
}

inline std::int64_t row_begin(const Rows& R, int s) {
  return R.begins != nullptr ? R.begins[s] : R.offsets[s];
}
inline std::int64_t row_end(const Rows& R, int s) {
  return R.ends != nullptr ? R.ends[s] : R.offsets[s + 1];
}

// The codes of one chunk: kW entries of a row, the tail padded with the dummy.
struct Chunk {
  std::int32_t slot[kW];
  const double* p[kW];
  const double* sh[kW];
};

inline void decode(const std::uint32_t* e, const Rows& R, Chunk& c) {
  for (int l = 0; l < kW; ++l) {
    c.slot[l] = static_cast<std::int32_t>(e[l] & FluidNeighbors::kSlotMask);
    c.p[l] = R.pk + 8 * static_cast<std::ptrdiff_t>(c.slot[l]);
    c.sh[l] = R.shifts + 4 * (e[l] >> FluidNeighbors::kSlotBits);
  }
}

// Copies the last m < kW entries of a row and pads them with the dummy.
inline const std::uint32_t* pad_tail(const std::uint32_t* e, int m, const Rows& R,
                                     std::uint32_t* tail) {
  for (int l = 0; l < kW; ++l)
    tail[l] = l < m ? e[l]
                    : (static_cast<std::uint32_t>(R.dummy) |
                       (FluidNeighbors::kNoShiftCode << FluidNeighbors::kSlotBits));
  return tail;
}

// Calls fn(codes) for each chunk of kW entries of row s's part, the last one padded.
template <class Fn>
inline void for_chunks(const Rows& R, int s, Fn&& fn) {
  const std::int64_t b = row_begin(R, s);
  const int m = static_cast<int>(row_end(R, s) - b);
  const std::uint32_t* e = R.entries + b;
  int k = 0;
  for (; k + kW <= m; k += kW) fn(e + k);
  if (k < m) {
    std::uint32_t tail[kW];
    fn(pad_tail(e + k, m - k, R, tail));
  }
}

// As for_chunks, over the live entries only (Rows::live: the pairs within the support at the
// density pass), in row order, kW at a time, the last chunk padded; all entries without them.
// The live entries are compacted branch-free (compress) a batch of mask bytes at a time, and the
// full chunks handed out after each batch (the rest carried over): the same chunks as one
// compaction of the whole row.
template <class Fn>
inline void for_live_chunks(const Rows& R, int s, Fn&& fn) {
  if (R.live == nullptr) {
    for_chunks(R, s, fn);
    return;
  }
  const std::int64_t o = R.offsets[s];
  const std::int64_t b = row_begin(R, s) - o, e = row_end(R, s) - o;
  if (b == e) return;
  const std::uint8_t* mask = R.live + R.live_chunk[s];
  const std::uint32_t* ent = R.entries + o;
  constexpr int kBatch = 8;  // mask bytes per batch
  // carried (< kW) + kBatch chunks + kW written past the last live entry
  alignas(64) std::uint32_t codes[(kBatch + 2) * kW];
  int m = 0;
  const std::int64_t j0 = b / kW, j1 = (e + kW - 1) / kW;
  for (std::int64_t j = j0; j < j1;) {
    const std::int64_t jb = j + kBatch < j1 ? j + kBatch : j1;
    for (; j < jb; ++j) {
      unsigned bits = mask[j];
      if (j == j0) bits &= ~0u << (b - j * kW);
      const std::uint32_t* src = ent + j * kW;
      std::uint32_t last[kW];  // the row's last, partial chunk: not read past the row
      if (j == j1 - 1 && e - j * kW < kW) {
        const int n = static_cast<int>(e - j * kW);
        bits &= (1u << n) - 1;
        for (int l = 0; l < kW; ++l) last[l] = l < n ? src[l] : 0u;
        src = last;
      }
      m += compress(src, bits, codes + m);
    }
    int k = 0;
    for (; k + kW <= m; k += kW) fn(static_cast<const std::uint32_t*>(codes + k));
    for (int l = 0; l < m - k; ++l) codes[l] = codes[k + l];
    m -= k;
  }
  if (m > 0) {
    std::uint32_t tail[kW];
    fn(static_cast<const std::uint32_t*>(pad_tail(codes, m, R, tail)));
  }
}

// The pair geometry of a chunk: r = y_s - y_t (with the image), r2, 1/r, r and F(r), F = 0 for
// coincident particles (r2 = 0: they exert nothing, as the scalar loops).
struct PairGeometry {
  vd dx, dy, dz, r2, rinv, F;
};
template <KernelKind K>
inline PairGeometry pair_geometry(vd xi, vd yi, vd zi, vd X, vd Y, vd Z, const KernelCoeffs& kc) {
  const vd zero = {}, one = bcast(1.0);
  PairGeometry g;
  g.dx = xi - X;
  g.dy = yi - Y;
  g.dz = zi - Z;
  g.r2 = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
  const auto pos = g.r2 > zero;
  const vd r2s = pos ? g.r2 : one;
  g.rinv = one / vsqrt(r2s);
  g.F = pos ? kernel_f<K>(r2s * g.rinv, g.rinv, kc) : zero;
  return g;
}

inline vd vabs(vd v) {
  const vd z = {};
  return v < z ? -v : v;
}

template <KernelKind K>
void density_rows_t(const Rows& R, const KernelCoeffs& kc, int s_begin, int s_end, double* buf) {
  for (int s = s_begin; s < s_end; ++s) {
    const double* ps = R.pk + 8 * static_cast<std::ptrdiff_t>(s);
    const vd xi = bcast(ps[0]), yi = bcast(ps[1]), zi = bcast(ps[2]);
    vd sum = {};
    // the live mask of each chunk of the row (lane l: entry kW j + l of the row)
    std::uint8_t* mask = R.live != nullptr ? R.live + R.live_chunk[s] : nullptr;
    for_chunks(R, s, [&](const std::uint32_t* codes) SPHLUB_INLINE {
      Chunk c;
      decode(codes, R, c);
      vd X, Y, Z;
      gather_xyz(c.p, c.sh, X, Y, Z);
      const vd dx = xi - X, dy = yi - Y, dz = zi - Z;
      const vd r = vsqrt(dx * dx + dy * dy + dz * dz);
      const vd w = kernel_w<K>(r, kc);
      sum += w;
      for (int l = 0; l < kW; ++l) buf[c.slot[l]] += w[l];
      if (mask != nullptr) *mask++ = static_cast<std::uint8_t>(lane_bits(r < bcast(kc.support)));
    });
    buf[s] += hsum(sum);
  }
}

// The pair force of fluid_pairs.hpp with pd2_sum = P_i + P_j and w = F/(d_i d_j):
// f = [pd2_sum F - w b (r.v)/r2] r - w a v.
struct Force {
  vd x, y, z;
};
inline Force pair_force(vd pd2_sum, vd F, vd w, vd rx, vd ry, vd rz, vd rinv, vd vx, vd vy, vd vz,
                        double a, double b) {
  const vd rv = rx * vx + ry * vy + rz * vz;
  const vd A = pd2_sum * F - (w * b) * (rv * (rinv * rinv));
  const vd B = w * a;
  return {A * rx - B * vx, A * ry - B * vy, A * rz - B * vz};
}

inline void scatter(const Chunk& c, double* buf4, vd fx, vd fy, vd fz) {  // buf[t] -= f
  double* dst[kW];
  for (int l = 0; l < kW; ++l) dst[l] = buf4 + 4 * static_cast<std::ptrdiff_t>(c.slot[l]);
  scatter_sub(dst, fx, fy, fz);
}

inline void add_row(double* buf4, int s, vd sx, vd sy, vd sz) {
  double* bs = buf4 + 4 * static_cast<std::ptrdiff_t>(s);
  bs[0] += hsum(sx);
  bs[1] += hsum(sy);
  bs[2] += hsum(sz);
}

// Row s's own particle, in every lane: position, P = p/d^2, velocity, 1/d.
struct RowParticle {
  vd x, y, z, pd, vx, vy, vz, id;
};
inline RowParticle row_particle(const Rows& R, int s) {
  const double* ps = R.pk + 8 * static_cast<std::ptrdiff_t>(s);
  return {bcast(ps[0]), bcast(ps[1]), bcast(ps[2]), bcast(ps[3]),
          bcast(ps[4]), bcast(ps[5]), bcast(ps[6]), bcast(ps[7])};
}

// A chunk's neighbours: their codes decoded, their packed data gathered, the pair geometry.
struct Neighbours {
  Chunk c;
  vd X, Y, Z, P, VX, VY, VZ, ID;
  PairGeometry g;
};
template <KernelKind K>
inline Neighbours neighbours(const std::uint32_t* codes, const Rows& R, const RowParticle& i,
                             const KernelCoeffs& kc) {
  Neighbours n;
  decode(codes, R, n.c);
  gather_all(n.c.p, n.c.sh, n.X, n.Y, n.Z, n.P, n.VX, n.VY, n.VZ, n.ID);
  n.g = pair_geometry<K>(i.x, i.y, i.z, n.X, n.Y, n.Z, kc);
  return n;
}

// The walls' forces of a pass, lane by lane until flushed: -f on side 0 where m0, side 1 where m1.
struct WallSums {
  vd x[2] = {{}, {}}, y[2] = {{}, {}}, z[2] = {{}, {}};
  template <class Mask>  // the comparison result type
  void take(Mask m0, Mask m1, const Force& f) {
    const vd zero = {};
    x[0] -= m0 ? f.x : zero;
    y[0] -= m0 ? f.y : zero;
    z[0] -= m0 ? f.z : zero;
    x[1] -= m1 ? f.x : zero;
    y[1] -= m1 ? f.y : zero;
    z[1] -= m1 ? f.z : zero;
  }
  void flush(double wall[6]) const {
    for (int side = 0; side < 2; ++side) {
      wall[3 * side] += hsum(x[side]);
      wall[3 * side + 1] += hsum(y[side]);
      wall[3 * side + 2] += hsum(z[side]);
    }
  }
};

// torque[4 k_l + 0..2] -= (qx, qy, qz)[l], lane by lane, by scatter_sub; the lanes without a
// sphere (k_l = -1) write to the scratch row before torque[0].
inline void torque_sub(double* torque, const int k[kW], vd qx, vd qy, vd qz) {
  double* dst[kW];
  for (int l = 0; l < kW; ++l) dst[l] = torque + 4 * static_cast<std::ptrdiff_t>(k[l]);
  scatter_sub(dst, qx, qy, qz);
}

template <KernelKind K>
void force_rows_t(const Rows& R, const KernelCoeffs& kc, double a, double b, int s_begin, int s_end,
                  double* buf4) {
  for (int s = s_begin; s < s_end; ++s) {
    const RowParticle i = row_particle(R, s);
    vd sx = {}, sy = {}, sz = {};
    for_live_chunks(R, s, [&](const std::uint32_t* codes) SPHLUB_INLINE {
      const Neighbours n = neighbours<K>(codes, R, i, kc);
      const PairGeometry& g = n.g;
      const Force f = pair_force(i.pd + n.P, g.F, g.F * i.id * n.ID, g.dx, g.dy, g.dz, g.rinv,
                                 i.vx - n.VX, i.vy - n.VY, i.vz - n.VZ, a, b);
      sx += f.x;
      sy += f.y;
      sz += f.z;
      scatter(n.c, buf4, f.x, f.y, f.z);
    });
    add_row(buf4, s, sx, sy, sz);
  }
}

// Fluid-wall pairs (fluid_pairs.hpp, WallBc): f on the fluid particle A from the wall particle
// B, r = x_A - x_B, v = beta (v_A - v_wall), P_B = P_A, d_B = d_A.
template <KernelKind K>
void wall_rows_t(const Rows& R, const KernelCoeffs& kc, double a, double b,
                 const std::int32_t* kind, const WallBc& bc, int s_begin, int s_end, double* buf4,
                 double wall[6]) {
  const vd zero = {}, one = bcast(1.0), z0 = bcast(bc.z[0]), z1 = bcast(bc.z[1]);
  const vd u0 = bcast(bc.speed[0]), u1 = bcast(bc.speed[1]);
  WallSums ws;
  for (int s = s_begin; s < s_end; ++s) {
    if (row_begin(R, s) == row_end(R, s)) continue;
    const RowParticle i = row_particle(R, s);
    const bool fluid_row = kind[s] < 0;
    vd sx = {}, sy = {}, sz = {};
    for_live_chunks(R, s, [&](const std::uint32_t* codes) SPHLUB_INLINE {
      const Neighbours n = neighbours<K>(codes, R, i, kc);
      const PairGeometry& g = n.g;
      vd side = {};  // 1 on side 1
      if (fluid_row) {
        for (int l = 0; l < kW; ++l) side[l] = n.c.slot[l] != R.dummy && kind[n.c.slot[l]] == 1;
      } else {
        side = bcast(kind[s] == 1 ? 1.0 : 0.0);
      }
      const auto top = side > zero;
      const vd zw = top ? z1 : z0, uw = top ? u1 : u0;
      // A: the fluid particle (s in a fluid row, t in a wall row)
      const vd sa = vabs((fluid_row ? i.z : n.Z) - zw), sb = vabs((fluid_row ? n.Z : i.z) - zw);
      vd beta = one + sb / (sa > bcast(bc.floor) ? sa : bcast(bc.floor));
      beta = beta < bcast(bc.beta_max) ? beta : bcast(bc.beta_max);
      const vd vx = beta * ((fluid_row ? i.vx : n.VX) - uw), vy = beta * (fluid_row ? i.vy : n.VY),
               vz = beta * (fluid_row ? i.vz : n.VZ);
      const vd pa = fluid_row ? i.pd : n.P, ia = fluid_row ? i.id : n.ID;
      const vd sg = fluid_row ? one : -one;  // r = x_A - x_B = sg (y_s - y_t)
      const Force f = pair_force(pa + pa, g.F, g.F * ia * ia, sg * g.dx, sg * g.dy, sg * g.dz,
                                 g.rinv, vx, vy, vz, a, b);
      if (fluid_row) {
        sx += f.x;
        sy += f.y;
        sz += f.z;
      } else {
        scatter(n.c, buf4, -f.x, -f.y, -f.z);
      }
      ws.take(~top, top, f);
    });
    if (fluid_row) add_row(buf4, s, sx, sy, sz);
  }
  ws.flush(wall);
}

// Fluid-sphere pairs (fluid_pairs.hpp, SphereBc): fluid particle f, boundary particle c of
// sphere k; r = r_fc = x_f - x_c, x_f from the centre = r_fc + offset_c.
template <KernelKind K>
void sphere_rows_t(const Rows& R, const KernelCoeffs& kc, double a, double b,
                   const std::int32_t* kind, const SphereBc& bc, int s_begin, int s_end,
                   double* buf4, double* torque) {
  const vd zero = {}, one = bcast(1.0), fl = bcast(bc.floor), bm1 = bcast(bc.beta_max - 1.0);
  for (int s = s_begin; s < s_end; ++s) {
    if (row_begin(R, s) == row_end(R, s)) continue;
    const RowParticle i = row_particle(R, s);
    const bool fluid_row = kind[s] < 0;
    const int ks = fluid_row ? 0 : kind[s] - 2;
    // a boundary particle's row: its offset and sphere, the same in every lane
    const double* so = bc.offset + 4 * static_cast<std::ptrdiff_t>(fluid_row ? 0 : s);
    const double* sb = bc.body + 8 * static_cast<std::ptrdiff_t>(ks);
    const vd sox = bcast(so[0]), soy = bcast(so[1]), soz = bcast(so[2]);
    const vd svx = bcast(sb[0]), svy = bcast(sb[1]), svz = bcast(sb[2]), sa = bcast(sb[3]);
    const vd swx = bcast(sb[4]), swy = bcast(sb[5]), swz = bcast(sb[6]);
    vd sx = {}, sy = {}, sz = {}, tx = {}, ty = {}, tz = {};
    for_live_chunks(R, s, [&](const std::uint32_t* codes) SPHLUB_INLINE {
      const Neighbours n = neighbours<K>(codes, R, i, kc);
      const Chunk& c = n.c;
      const PairGeometry& g = n.g;
      // per lane: the boundary particle's offset and its sphere (V, a, W); one sphere in its row
      // (kl: the lane's sphere, -1 for the dummy)
      int kl[kW] = {};
      vd ox = sox, oy = soy, oz = soz, bvx = svx, bvy = svy, bvz = svz, ba = sa, bwx = swx,
         bwy = swy, bwz = swz;
      if (fluid_row) {
        const double* op[kW];
        const double* bp[kW];
        for (int l = 0; l < kW; ++l) {
          const int cs = c.slot[l];
          kl[l] = cs != R.dummy ? kind[cs] - 2 : -1;
          op[l] = bc.offset + 4 * static_cast<std::ptrdiff_t>(cs);
          bp[l] = bc.body + 8 * static_cast<std::ptrdiff_t>(kl[l] >= 0 ? kl[l] : 0);
        }
        vd unused;
        gather_xyz<false>(op, nullptr, ox, oy, oz);
        gather_all<false>(bp, nullptr, bvx, bvy, bvz, ba, bwx, bwy, bwz, unused);
      }
      const vd sg = fluid_row ? one : -one;  // r_fc = sg (y_s - y_t)
      const vd rx = sg * g.dx, ry = sg * g.dy, rz = sg * g.dz;
      const vd fvx = fluid_row ? i.vx : n.VX, fvy = fluid_row ? i.vy : n.VY,
               fvz = fluid_row ? i.vz : n.VZ;
      const vd cvx = fluid_row ? n.VX : i.vx, cvy = fluid_row ? n.VY : i.vy,
               cvz = fluid_row ? n.VZ : i.vz;
      const vd pf = fluid_row ? i.pd : n.P, idf = fluid_row ? i.id : n.ID;
      const vd xfx = rx + ox, xfy = ry + oy, xfz = rz + oz;
      const vd rf2 = xfx * xfx + xfy * xfy + xfz * xfz;
      const auto nz = rf2 > zero;
      const vd rf = vsqrt(nz ? rf2 : one);
      const auto outside = nz & (rf - ba > zero);
      const vd dfs = rf - ba;
      // 1 / rf and 1 / max(d_fs, floor) from one division (1 where inside: unused there)
      const vd den = outside ? (dfs > fl ? dfs : fl) : one;
      const vd inv = one / (rf * den);
      const vd irf = den * inv, idfs = rf * inv;
      const vd nx = xfx * irf, ny = xfy * irf, nzv = xfz * irf;
      const vd dcs = ba - (ox * nx + oy * ny + oz * nzv);
      const vd q = vmax0(dcs) * idfs;
      const vd beta = one + (q < bm1 ? q : bm1);
      // W x r_fc (the rigid form's rotation part, and the rigid torque's subtraction)
      const vd wrx = bwy * rz - bwz * ry, wry = bwz * rx - bwx * rz, wrz = bwx * ry - bwy * rx;
      vd vx, vy, vz;
      if (bc.rigid) {  // beta (v_f - V - W x x_f) + W x r_fc
        const vd ux = bvx + (bwy * xfz - bwz * xfy), uy = bvy + (bwz * xfx - bwx * xfz),
                 uz = bvz + (bwx * xfy - bwy * xfx);
        vx = beta * (fvx - ux) + wrx;
        vy = beta * (fvy - uy) + wry;
        vz = beta * (fvz - uz) + wrz;
      } else {  // beta (v_f - V - W x (a n))
        const vd anx = ba * nx, any = ba * ny, anz = ba * nzv;
        vx = beta * (fvx - (bvx + (bwy * anz - bwz * any)));
        vy = beta * (fvy - (bvy + (bwz * anx - bwx * anz)));
        vz = beta * (fvz - (bvz + (bwx * any - bwy * anx)));
      }
      vx = outside ? vx : fvx - cvx;
      vy = outside ? vy : fvy - cvy;
      vz = outside ? vz : fvz - cvz;
      const vd w = g.F * idf * idf;
      const Force f = pair_force(pf + pf, g.F, w, rx, ry, rz, g.rinv, vx, vy, vz, a, b);
      // torque -arm x f', arm = a n outside (x_c - X inside); f' = f - f_rigid for the rigid form
      // outside, f_rigid = -w (a W x r + b (r.(W x r))/r2 r)
      const vd arx = outside ? ba * nx : ox, ary = outside ? ba * ny : oy,
               arz = outside ? ba * nzv : oz;
      vd gx = f.x, gy = f.y, gz = f.z;
      if (bc.rigid) {
        const Force fr = pair_force(zero, zero, w, rx, ry, rz, g.rinv, wrx, wry, wrz, a, b);
        gx = outside ? gx - fr.x : gx;  // fr = f_rigid
        gy = outside ? gy - fr.y : gy;
        gz = outside ? gz - fr.z : gz;
      }
      const vd qx = ary * gz - arz * gy, qy = arz * gx - arx * gz, qz = arx * gy - ary * gx;
      if (fluid_row) {
        sx += f.x;
        sy += f.y;
        sz += f.z;
        scatter(c, buf4, f.x, f.y, f.z);
        torque_sub(torque, kl, qx, qy, qz);
      } else {
        sx -= f.x;
        sy -= f.y;
        sz -= f.z;
        scatter(c, buf4, -f.x, -f.y, -f.z);
        tx -= qx;
        ty -= qy;
        tz -= qz;
      }
    });
    add_row(buf4, s, sx, sy, sz);
    if (!fluid_row) {
      double* tk = torque + 4 * static_cast<std::ptrdiff_t>(ks);
      tk[0] += hsum(tx);
      tk[1] += hsum(ty);
      tk[2] += hsum(tz);
    }
  }
}

// Pairs of two rigid particles that interact (boundary particles of two spheres, or of a sphere
// and a wall): the plain pair force of each particle's own pressure and density, and its
// share to the walls and the spheres' torques (fluid_pairs.hpp, rigid_rows).
template <KernelKind K>
void rigid_rows_t(const Rows& R, const KernelCoeffs& kc, double a, double b,
                  const std::int32_t* kind, const double* offset, int s_begin, int s_end,
                  double* buf4, double wall[6], double* torque) {
  const vd zero = {};
  WallSums ws;
  for (int s = s_begin; s < s_end; ++s) {
    if (row_begin(R, s) == row_end(R, s)) continue;
    const RowParticle i = row_particle(R, s);
    const int ks = kind[s];
    const double* so = offset + 4 * static_cast<std::ptrdiff_t>(s);
    const vd sox = bcast(so[0]), soy = bcast(so[1]), soz = bcast(so[2]);
    vd sx = {}, sy = {}, sz = {};
    for_live_chunks(R, s, [&](const std::uint32_t* codes) SPHLUB_INLINE {
      const Neighbours n = neighbours<K>(codes, R, i, kc);
      const PairGeometry& g = n.g;
      const Force f = pair_force(i.pd + n.P, g.F, g.F * i.id * n.ID, g.dx, g.dy, g.dz, g.rinv,
                                 i.vx - n.VX, i.vy - n.VY, i.vz - n.VZ, a, b);
      sx += f.x;
      sy += f.y;
      sz += f.z;
      scatter(n.c, buf4, f.x, f.y, f.z);
      // the neighbours' kinds: a wall particle's side takes -f, a sphere's torque -o_t x f
      int kt[kW];  // the lane's sphere, -1 for none
      const double* op[kW];
      vd side0 = {}, side1 = {};
      bool any_sphere = false;
      for (int l = 0; l < kW; ++l) {
        const int k = n.c.slot[l] != R.dummy ? kind[n.c.slot[l]] : -1;
        side0[l] = k == 0;
        side1[l] = k == 1;
        kt[l] = k >= 2 ? k - 2 : -1;
        any_sphere = any_sphere || k >= 2;
        op[l] = offset + 4 * static_cast<std::ptrdiff_t>(n.c.slot[l]);
      }
      ws.take(side0 > zero, side1 > zero, f);
      if (any_sphere) {
        vd ox, oy, oz;
        gather_xyz<false>(op, nullptr, ox, oy, oz);
        torque_sub(torque, kt, oy * f.z - oz * f.y, oz * f.x - ox * f.z, ox * f.y - oy * f.x);
      }
    });
    add_row(buf4, s, sx, sy, sz);
    if (ks < 2) {  // a wall particle's row: its side takes the row's sum
      wall[3 * ks] += hsum(sx);
      wall[3 * ks + 1] += hsum(sy);
      wall[3 * ks + 2] += hsum(sz);
    } else {  // a sphere's: the torque of the row's sum about its centre, o_s x f
      double* tk = torque + 4 * static_cast<std::ptrdiff_t>(ks - 2);
      tk[0] += hsum(soy * sz - soz * sy);
      tk[1] += hsum(soz * sx - sox * sz);
      tk[2] += hsum(sox * sy - soy * sx);
    }
  }
  ws.flush(wall);
}

void density_rows_impl(const Rows& R, const KernelCoeffs& kc, int s0, int s1, double* buf) {
  if (kc.kind == KernelKind::kQuintic) {
    density_rows_t<KernelKind::kQuintic>(R, kc, s0, s1, buf);
  } else {
    density_rows_t<KernelKind::kWendlandC2>(R, kc, s0, s1, buf);
  }
}

void force_rows_impl(const Rows& R, const KernelCoeffs& kc, double a, double b, int s0, int s1,
                     double* buf4) {
  if (kc.kind == KernelKind::kQuintic) {
    force_rows_t<KernelKind::kQuintic>(R, kc, a, b, s0, s1, buf4);
  } else {
    force_rows_t<KernelKind::kWendlandC2>(R, kc, a, b, s0, s1, buf4);
  }
}

void wall_rows_impl(const Rows& R, const KernelCoeffs& kc, double a, double b,
                    const std::int32_t* kind, const WallBc& bc, int s0, int s1, double* buf4,
                    double wall[6]) {
  if (kc.kind == KernelKind::kQuintic) {
    wall_rows_t<KernelKind::kQuintic>(R, kc, a, b, kind, bc, s0, s1, buf4, wall);
  } else {
    wall_rows_t<KernelKind::kWendlandC2>(R, kc, a, b, kind, bc, s0, s1, buf4, wall);
  }
}

void sphere_rows_impl(const Rows& R, const KernelCoeffs& kc, double a, double b,
                      const std::int32_t* kind, const SphereBc& bc, int s0, int s1, double* buf4,
                      double* torque) {
  if (kc.kind == KernelKind::kQuintic) {
    sphere_rows_t<KernelKind::kQuintic>(R, kc, a, b, kind, bc, s0, s1, buf4, torque);
  } else {
    sphere_rows_t<KernelKind::kWendlandC2>(R, kc, a, b, kind, bc, s0, s1, buf4, torque);
  }
}

void rigid_rows_impl(const Rows& R, const KernelCoeffs& kc, double a, double b,
                     const std::int32_t* kind, const double* offset, int s0, int s1, double* buf4,
                     double wall[6], double* torque) {
  if (kc.kind == KernelKind::kQuintic) {
    rigid_rows_t<KernelKind::kQuintic>(R, kc, a, b, kind, offset, s0, s1, buf4, wall, torque);
  } else {
    rigid_rows_t<KernelKind::kWendlandC2>(R, kc, a, b, kind, offset, s0, s1, buf4, wall, torque);
  }
}
