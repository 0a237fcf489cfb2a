// Spring and dashpot forces: the hot loop. f_a += (k (L - L0) + c (dv . d) / L) d / L, f_b -= the same,
// with d = x_b - x_a, L = |d|, dv = v_b - v_a. Zero-length springs (L0 = 0) need no direction and are
// well defined at L = 0 (the length is floored at 1e-12 m).
#pragma once

#include <cstddef>

#include "physics/model.hpp"

namespace hysim::physics {

//! Adds the forces of all springs [N] to f (4 floats per node) from positions x [m] and velocities v
//! [m/s]; four springs at a time with SSE2 (the x86-64 baseline), scalar elsewhere.
void accumulate_spring_forces(const Model& model, const float* x, const float* v, float* f);

//! The same forces, one spring at a time in plain scalar code: the reference the SIMD loop is tested against.
void accumulate_spring_forces_scalar(const Model& model, const float* x, const float* v, float* f);

}  // namespace hysim::physics
