#include <emmintrin.h>

#include "avoidance/field_kernel.hpp"

namespace {

// Eight lanes as two SSE2 registers, in the same lane order as the AVX2 build.
struct V {
  __m128 lo, hi;
  static V set1(float f) { return {_mm_set1_ps(f), _mm_set1_ps(f)}; }
  static V load(const float* p) { return {_mm_loadu_ps(p), _mm_loadu_ps(p + 4)}; }
  static void store(float* p, V v) { _mm_storeu_ps(p, v.lo), _mm_storeu_ps(p + 4, v.hi); }
#define PAV_V_OP(name, op)                   \
  static V name(V a, V b) {                  \
    return {op(a.lo, b.lo), op(a.hi, b.hi)}; \
  }
  PAV_V_OP(add, _mm_add_ps)
  PAV_V_OP(sub, _mm_sub_ps)
  PAV_V_OP(mul, _mm_mul_ps)
  PAV_V_OP(div, _mm_div_ps)
  PAV_V_OP(min, _mm_min_ps)
  PAV_V_OP(max, _mm_max_ps)
  PAV_V_OP(andm, _mm_and_ps)
  PAV_V_OP(andnot, _mm_andnot_ps)
  PAV_V_OP(orm, _mm_or_ps)
  PAV_V_OP(lt, _mm_cmplt_ps)
  PAV_V_OP(le, _mm_cmple_ps)
  PAV_V_OP(gt, _mm_cmpgt_ps)
  PAV_V_OP(eq, _mm_cmpeq_ps)
#undef PAV_V_OP
  static V sqrt(V a) {
    return {_mm_sqrt_ps(a.lo), _mm_sqrt_ps(a.hi)};
  }
  static V abs(V a) {
    return andnot(set1(-0.0f), a);
  }
  // 4 packed xyz points -> x, y, z registers (x0y0z0x1 y1z1x2y2 z2x3y3z3).
  static void load4(const float* q, __m128& x, __m128& y, __m128& z) {
    const __m128 a = _mm_loadu_ps(q), b = _mm_loadu_ps(q + 4), c = _mm_loadu_ps(q + 8);
    x = _mm_shuffle_ps(a, _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 0, 3, 2)), _MM_SHUFFLE(3, 0, 3, 0));
    y = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)),
                       _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
    z = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)),
                       _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
  }
  static void load8(const float* q, V& x, V& y, V& z) {
    load4(q, x.lo, y.lo, z.lo);
    load4(q + 12, x.hi, y.hi, z.hi);
  }
};

#include "avoidance/field_kernel.inl"

}  // namespace

namespace pav::avoidance::detail {

void cloudKernelSse2(const KernelParams& k, const float* xyz, std::size_t n_points, KernelSums& out) {
  runKernel<V>(k, xyz, n_points, out);
}

bool cpuHasAvx2() {
  return __builtin_cpu_supports("avx2");
}

}  // namespace pav::avoidance::detail
