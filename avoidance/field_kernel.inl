// The kernel body, included by field_sse2.cpp and field_avx2.cpp with their
// own lane type V (in an anonymous namespace there, so each instantiation has
// internal linkage and no AVX2 code can be merged into the SSE2 build).
// Uses no std:: templates for the same reason.
//
// Per point the force is c_p * p + c_v * v (eqs 11-12 with n = p / r), so only
// four scalars are summed per lane and v is applied once at the end. Lane sums
// go to double every block, so a million points keep float's precision.
//
// The steps are functions forced inline: the loop compiles as one body.
#define PAV_KERNEL_INLINE [[gnu::always_inline]] inline

// The parameters broadcast to every lane.
template <class V>
struct KernelLanes {
  V zero, one, inf, vx, vy, vz, mu, inv_a, half_inv_a, r_soi, gap_min, min_r2, cos_h, sin_h, cos_v, sin_v;
  bool dynamic;
  explicit KernelLanes(const pav::avoidance::detail::KernelParams& k)
      : zero(V::set1(0.0f)),
        one(V::set1(1.0f)),
        inf(V::set1(__builtin_inff())),
        vx(V::set1(k.vx)),
        vy(V::set1(k.vy)),
        vz(V::set1(k.vz)),
        mu(V::set1(k.mu)),
        inv_a(V::set1(k.inv_a)),
        half_inv_a(V::set1(k.half_inv_a)),
        r_soi(V::set1(k.r_soi)),
        gap_min(V::set1(k.gap_min)),
        min_r2(V::set1(k.min_r2)),
        cos_h(V::set1(k.cos_h)),
        sin_h(V::set1(k.sin_h)),
        cos_v(V::set1(k.cos_v)),
        sin_v(V::set1(k.sin_v)),
        dynamic(k.dynamic) {}
};

// One block's sums, per lane.
template <class V>
struct LaneSums {
  V sx, sy, sz, sv, closest, n_set, n_beyond, n_bad;
  explicit LaneSums(const KernelLanes<V>& c)
      : sx(c.zero),
        sy(c.zero),
        sz(c.zero),
        sv(c.zero),
        closest(c.inf),
        n_set(c.zero),
        n_beyond(c.zero),
        n_bad(c.zero) {}
};

// A block's lane sums into the double totals.
template <class V>
PAV_KERNEL_INLINE void flush(const LaneSums<V>& s, pav::avoidance::detail::KernelSums& out) {
  float l[6][8];
  V::store(l[0], s.sx), V::store(l[1], s.sy), V::store(l[2], s.sz), V::store(l[3], s.sv);
  V::store(l[4], s.n_set), V::store(l[5], s.n_beyond);
  float c[8], b[8];
  V::store(c, s.closest), V::store(b, s.n_bad);
  for (int i = 0; i < 8; ++i) {
    out.sx += l[0][i], out.sy += l[1][i], out.sz += l[2][i], out.sv += l[3][i];
    out.n_set += static_cast<std::size_t>(l[4][i]);
    out.n_beyond += static_cast<std::size_t>(l[5][i]);
    out.n_bad += static_cast<std::size_t>(b[i]);
    if (c[i] < out.closest) out.closest = c[i];
  }
}

// Eqs 1-12 for eight points into the block's sums.
template <class V>
PAV_KERNEL_INLINE void addPoints(const KernelLanes<V>& c, V x, V y, V z, V lane_ok, LaneSums<V>& s) {
  // inf * 0 and NaN * 0 are NaN: false for any non-finite coordinate. Such
  // lanes become the origin so no NaN reaches the masked sums.
  const V finite = V::eq(V::add(V::add(V::mul(x, c.zero), V::mul(y, c.zero)), V::mul(z, c.zero)), c.zero);
  x = V::andm(finite, x), y = V::andm(finite, y), z = V::andm(finite, z);
  const V r2 = V::add(V::add(V::mul(x, x), V::mul(y, y)), V::mul(z, z));
  const V valid = V::gt(r2, c.min_r2);
  const V r = V::sqrt(r2);
  const V inv_r = V::div(c.one, r);
  const V fov = V::andm(V::le(V::mul(c.cos_h, V::abs(y)), V::mul(c.sin_h, x)),
                        V::le(V::mul(c.cos_v, V::abs(z)), V::mul(c.sin_v, x)));
  s.closest = V::min(s.closest, V::orm(V::andm(valid, r), V::andnot(valid, c.inf)));
  s.n_bad = V::add(s.n_bad, V::andnot(valid, lane_ok));

  V in_set, push, c_p, c_v;
  if (c.dynamic) {
    const V v_vo = V::mul(V::add(V::add(V::mul(c.vx, x), V::mul(c.vy, y)), V::mul(c.vz, z)), inv_r);  // eq 1
    const V v_app = V::max(v_vo, c.zero);
    const V gap = V::sub(r, V::mul(V::mul(v_app, v_app), c.half_inv_a));  // r - r_m, eq 2
    in_set = V::andm(V::andm(valid, fov), V::lt(gap, c.r_soi));
    push = V::andm(in_set, V::gt(v_vo, c.zero));
    s.n_beyond = V::add(s.n_beyond, V::andm(V::andm(push, V::le(gap, c.zero)), c.one));
    const V g = V::max(gap, c.gap_min);
    const V w = V::div(c.mu, V::mul(g, g));
    const V kk = V::mul(V::mul(v_vo, c.inv_a), inv_r);  // v_vo / (a r)
    c_v = V::mul(w, kk);
    // c_n = -w (1 + v_vo / a) - c_v v_vo; the force along n is c_n, along p c_n / r
    const V c_n = V::sub(V::sub(c.zero, V::mul(w, V::add(c.one, V::mul(v_vo, c.inv_a)))), V::mul(c_v, v_vo));
    c_p = V::mul(c_n, inv_r);
  } else {
    in_set = V::andm(V::andm(valid, fov), V::lt(r, c.r_soi));
    push = in_set;
    const V g = V::max(r, c.gap_min);
    c_p = V::sub(c.zero, V::mul(V::div(c.mu, V::mul(g, g)), inv_r));
    c_v = c.zero;
  }
  s.n_set = V::add(s.n_set, V::andm(in_set, c.one));
  c_p = V::andm(push, c_p);
  s.sx = V::add(s.sx, V::mul(c_p, x));
  s.sy = V::add(s.sy, V::mul(c_p, y));
  s.sz = V::add(s.sz, V::mul(c_p, z));
  s.sv = V::add(s.sv, V::andm(push, c_v));
}

template <class V>
void runKernel(const pav::avoidance::detail::KernelParams& k, const float* xyz, std::size_t n_points,
               pav::avoidance::detail::KernelSums& out) {
  const KernelLanes<V> c(k);
  constexpr std::size_t kBlock = 2048;  // float counts stay exact far below 2^24 per lane
  float pad[24];
  std::size_t i = 0;
  while (i < n_points) {
    LaneSums<V> s(c);
    const std::size_t block_end = n_points - i > kBlock ? i + kBlock : n_points;
    for (; i < block_end; i += 8) {
      // The tail's last lanes read NaN padding and are not counted (lane_ok 0). Kept in the loop's body: as
      // a function of its own, inlined, it cost the SSE2 build 4 % (the loads were scheduled worse).
      const float* q = xyz + 3 * i;
      V lane_ok = c.one;
      if (block_end - i < 8) {
        const std::size_t m = block_end - i;
        for (std::size_t j = 0; j < 24; ++j) pad[j] = j < 3 * m ? q[j] : __builtin_nanf("");
        q = pad;
        float ok[8];
        for (std::size_t j = 0; j < 8; ++j) ok[j] = j < m ? 1.0f : 0.0f;
        lane_ok = V::load(ok);
      }
      V x, y, z;
      V::load8(q, x, y, z);
      addPoints(c, x, y, z, lane_ok, s);
    }
    flush(s, out);
  }
}

#undef PAV_KERNEL_INLINE
