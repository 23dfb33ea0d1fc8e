// Compiled with -mavx2 (see CMakeLists.txt); called only when the CPU has AVX2.
#include <immintrin.h>

#include "avoidance/field_kernel.hpp"

namespace {

// Eight lanes in one AVX register. Within each 128-bit half the shuffles act
// as in the SSE2 build, so lane i holds the same point in both builds.
struct V {
  __m256 v;
  static V set1(float f) { return {_mm256_set1_ps(f)}; }
  static V load(const float* p) { return {_mm256_loadu_ps(p)}; }
  static void store(float* p, V a) { _mm256_storeu_ps(p, a.v); }
#define PAV_V_OP(name, op)  \
  static V name(V a, V b) { \
    return {op(a.v, b.v)};  \
  }
#define PAV_V_CMP(name, pred)               \
  static V name(V a, V b) {                 \
    return {_mm256_cmp_ps(a.v, b.v, pred)}; \
  }
  PAV_V_OP(add, _mm256_add_ps)
  PAV_V_OP(sub, _mm256_sub_ps)
  PAV_V_OP(mul, _mm256_mul_ps)
  PAV_V_OP(div, _mm256_div_ps)
  PAV_V_OP(min, _mm256_min_ps)
  PAV_V_OP(max, _mm256_max_ps)
  PAV_V_OP(andm, _mm256_and_ps)
  PAV_V_OP(andnot, _mm256_andnot_ps)
  PAV_V_OP(orm, _mm256_or_ps)
  PAV_V_CMP(lt, _CMP_LT_OS)
  PAV_V_CMP(le, _CMP_LE_OS)
  PAV_V_CMP(gt, _CMP_GT_OS)
  PAV_V_CMP(eq, _CMP_EQ_OQ)
#undef PAV_V_OP
#undef PAV_V_CMP
  static V sqrt(V a) {
    return {_mm256_sqrt_ps(a.v)};
  }
  static V abs(V a) {
    return andnot(set1(-0.0f), a);
  }
  static __m256 pair(const float* lo, const float* hi) {
    return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(lo)), _mm_loadu_ps(hi), 1);
  }
  static void load8(const float* q, V& x, V& y, V& z) {
    const __m256 a = pair(q, q + 12), b = pair(q + 4, q + 16), c = pair(q + 8, q + 20);
    x.v = _mm256_shuffle_ps(a, _mm256_shuffle_ps(b, c, _MM_SHUFFLE(1, 0, 3, 2)), _MM_SHUFFLE(3, 0, 3, 0));
    y.v = _mm256_shuffle_ps(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)),
                            _mm256_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
    z.v = _mm256_shuffle_ps(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)),
                            _mm256_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
  }
};

#include "avoidance/field_kernel.inl"

}  // namespace

namespace pav::avoidance::detail {

void cloudKernelAvx2(const KernelParams& k, const float* xyz, std::size_t n_points, KernelSums& out) {
  runKernel<V>(k, xyz, n_points, out);
}

}  // namespace pav::avoidance::detail
