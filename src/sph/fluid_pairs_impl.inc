// Body of the SIMD pair passes (fluid_pairs.hpp), included by fluid_pairs.cpp once per
// instruction set inside its own namespace, after it defined: kW (lanes), vd (kW doubles), vm
// (the comparison mask type), bcast, vsqrt, gather_xyz, gather_all, scatter_sub.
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

template <KernelKind K>
void density_rows_t(const Rows& R, const KernelCoeffs& kc, int s_begin, int s_end, double* buf) {
  for (int s = s_begin; s < s_end; ++s) {
    const double* ps = R.pk + 8 * static_cast<std::ptrdiff_t>(s);
    const vd xi = bcast(ps[0]), yi = bcast(ps[1]), zi = bcast(ps[2]);
    vd sum = {};
    const std::uint32_t* e = R.entries + R.offsets[s];
    const int m = static_cast<int>(row_end(R, s) - R.offsets[s]);
    auto chunk = [&](const std::uint32_t* codes) {
      Chunk c;
      decode(codes, R, c);
      vd X, Y, Z;
      gather_xyz(c.p, c.sh, X, Y, Z);
      const vd dx = xi - X, dy = yi - Y, dz = zi - Z;
      const vd r = vsqrt(dx * dx + dy * dy + dz * dz);
      const vd w = kernel_w<K>(r, kc);
      sum += w;
      for (int l = 0; l < kW; ++l) buf[c.slot[l]] += w[l];
    };
    int k = 0;
    for (; k + kW <= m; k += kW) chunk(e + k);
    if (k < m) {
      std::uint32_t tail[kW];
      chunk(pad_tail(e + k, m - k, R, tail));
    }
    buf[s] += hsum(sum);
  }
}

template <KernelKind K>
void force_rows_t(const Rows& R, const KernelCoeffs& kc, double a, double b, int s_begin, int s_end,
                  double* buf4) {
  const vd zero = {}, one = bcast(1.0);
  for (int s = s_begin; s < s_end; ++s) {
    const double* ps = R.pk + 8 * static_cast<std::ptrdiff_t>(s);
    const vd xi = bcast(ps[0]), yi = bcast(ps[1]), zi = bcast(ps[2]), pdi = bcast(ps[3]);
    const vd vxi = bcast(ps[4]), vyi = bcast(ps[5]), vzi = bcast(ps[6]), idi = bcast(ps[7]);
    vd sx = {}, sy = {}, sz = {};
    const std::uint32_t* e = R.entries + R.offsets[s];
    const int m = static_cast<int>(row_end(R, s) - R.offsets[s]);
    auto chunk = [&](const std::uint32_t* codes) {
      Chunk c;
      decode(codes, R, c);
      vd X, Y, Z, P, VX, VY, VZ, ID;
      gather_all(c.p, c.sh, X, Y, Z, P, VX, VY, VZ, ID);
      const vd dx = xi - X, dy = yi - Y, dz = zi - Z;
      const vd r2 = dx * dx + dy * dy + dz * dz;
      const auto pos = r2 > zero;  // coincident particles exert nothing (as the pair loops did)
      const vd r2s = pos ? r2 : one;
      const vd rinv = one / vsqrt(r2s);
      const vd r = r2s * rinv;
      const vd F = pos ? kernel_f<K>(r, rinv, kc) : zero;
      const vd vx = vxi - VX, vy = vyi - VY, vz = vzi - VZ;
      const vd rv = dx * vx + dy * vy + dz * vz;
      const vd w = F * idi * ID;
      const vd A = (pdi + P) * F - (w * b) * (rv * (rinv * rinv));
      const vd B = w * a;
      const vd fx = A * dx - B * vx, fy = A * dy - B * vy, fz = A * dz - B * vz;
      sx += fx;
      sy += fy;
      sz += fz;
      double* dst[kW];
      for (int l = 0; l < kW; ++l) dst[l] = buf4 + 4 * static_cast<std::ptrdiff_t>(c.slot[l]);
      scatter_sub(dst, fx, fy, fz);
    };
    int k = 0;
    for (; k + kW <= m; k += kW) chunk(e + k);
    if (k < m) {
      std::uint32_t tail[kW];
      chunk(pad_tail(e + k, m - k, R, tail));
    }
    double* bs = buf4 + 4 * static_cast<std::ptrdiff_t>(s);
    bs[0] += hsum(sx);
    bs[1] += hsum(sy);
    bs[2] += hsum(sz);
  }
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
