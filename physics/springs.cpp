#include "physics/springs.hpp"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hysim::physics {

namespace {
constexpr float kMinLength = 1e-12f;  // [m] floor that keeps zero-length springs finite at L = 0
}

void accumulate_spring_forces_scalar(const Model& m, const float* x, const float* v, float* f) {
  for (const SpringBlock& sb : m.spring_blocks) {
    for (int lane = 0; lane < 4; ++lane) {
      const std::size_t a = 4 * std::size_t{sb.a[lane]}, b = 4 * std::size_t{sb.b[lane]};
      const float dx = x[b] - x[a], dy = x[b + 1] - x[a + 1], dz = x[b + 2] - x[a + 2];
      const float len = std::fmax(std::sqrt(dx * dx + dy * dy + dz * dz), kMinLength);
      const float inv = 1.0f / len;
      const float vd = (v[b] - v[a]) * dx + (v[b + 1] - v[a + 1]) * dy + (v[b + 2] - v[a + 2]) * dz;
      const float s = (sb.k[lane] * (len - sb.rest[lane]) + sb.c[lane] * vd * inv) * inv;
      f[a] += s * dx;
      f[a + 1] += s * dy;
      f[a + 2] += s * dz;
      f[b] -= s * dx;
      f[b + 1] -= s * dy;
      f[b + 2] -= s * dz;
    }
  }
}

#if defined(__SSE2__)
void accumulate_spring_forces(const Model& m, const float* x, const float* v, float* f) {
  // Gather four springs' (x, y, z, 0) rows, transpose to lanes, compute four forces at once, transpose
  // back and scatter one spring after the other (so springs of one block may share a node).
  const __m128 one = _mm_set1_ps(1.0f), min_len = _mm_set1_ps(kMinLength);
  for (const SpringBlock& sb : m.spring_blocks) {
    const std::size_t a0 = 4 * std::size_t{sb.a[0]}, a1 = 4 * std::size_t{sb.a[1]}, a2 = 4 * std::size_t{sb.a[2]},
                      a3 = 4 * std::size_t{sb.a[3]};
    const std::size_t b0 = 4 * std::size_t{sb.b[0]}, b1 = 4 * std::size_t{sb.b[1]}, b2 = 4 * std::size_t{sb.b[2]},
                      b3 = 4 * std::size_t{sb.b[3]};
    __m128 dx = _mm_sub_ps(_mm_loadu_ps(x + b0), _mm_loadu_ps(x + a0));
    __m128 dy = _mm_sub_ps(_mm_loadu_ps(x + b1), _mm_loadu_ps(x + a1));
    __m128 dz = _mm_sub_ps(_mm_loadu_ps(x + b2), _mm_loadu_ps(x + a2));
    __m128 dw = _mm_sub_ps(_mm_loadu_ps(x + b3), _mm_loadu_ps(x + a3));
    _MM_TRANSPOSE4_PS(dx, dy, dz, dw);
    __m128 ux = _mm_sub_ps(_mm_loadu_ps(v + b0), _mm_loadu_ps(v + a0));
    __m128 uy = _mm_sub_ps(_mm_loadu_ps(v + b1), _mm_loadu_ps(v + a1));
    __m128 uz = _mm_sub_ps(_mm_loadu_ps(v + b2), _mm_loadu_ps(v + a2));
    __m128 uw = _mm_sub_ps(_mm_loadu_ps(v + b3), _mm_loadu_ps(v + a3));
    _MM_TRANSPOSE4_PS(ux, uy, uz, uw);
    const __m128 l2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    const __m128 vd = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ux, dx), _mm_mul_ps(uy, dy)), _mm_mul_ps(uz, dz));
    const __m128 len = _mm_max_ps(_mm_sqrt_ps(l2), min_len);
    const __m128 inv = _mm_div_ps(one, len);
    const __m128 elastic = _mm_mul_ps(_mm_loadu_ps(sb.k), _mm_sub_ps(len, _mm_loadu_ps(sb.rest)));
    const __m128 viscous = _mm_mul_ps(_mm_mul_ps(_mm_loadu_ps(sb.c), vd), inv);
    const __m128 s = _mm_mul_ps(_mm_add_ps(elastic, viscous), inv);
    __m128 fx = _mm_mul_ps(s, dx), fy = _mm_mul_ps(s, dy), fz = _mm_mul_ps(s, dz), fw = _mm_setzero_ps();
    _MM_TRANSPOSE4_PS(fx, fy, fz, fw);
    _mm_storeu_ps(f + a0, _mm_add_ps(_mm_loadu_ps(f + a0), fx));
    _mm_storeu_ps(f + b0, _mm_sub_ps(_mm_loadu_ps(f + b0), fx));
    _mm_storeu_ps(f + a1, _mm_add_ps(_mm_loadu_ps(f + a1), fy));
    _mm_storeu_ps(f + b1, _mm_sub_ps(_mm_loadu_ps(f + b1), fy));
    _mm_storeu_ps(f + a2, _mm_add_ps(_mm_loadu_ps(f + a2), fz));
    _mm_storeu_ps(f + b2, _mm_sub_ps(_mm_loadu_ps(f + b2), fz));
    _mm_storeu_ps(f + a3, _mm_add_ps(_mm_loadu_ps(f + a3), fw));
    _mm_storeu_ps(f + b3, _mm_sub_ps(_mm_loadu_ps(f + b3), fw));
  }
}
#else
void accumulate_spring_forces(const Model& m, const float* x, const float* v, float* f) {
  accumulate_spring_forces_scalar(m, x, v, f);
}
#endif

}  // namespace hysim::physics
