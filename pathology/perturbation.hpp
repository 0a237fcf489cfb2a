// Smoothed random perturbation (paper section 3): per octave, i.i.d. x ~ U[-1, 1] on the 4-connected
// grid D (rings × points), smoothed by a circular Gaussian (periodic in phi), centred and scaled so
// that max |x| = 1, then weighted by the octave amplitude a0. The caller multiplies by r(p).
#pragma once

#include <cstdint>
#include <vector>

#include "base/random.hpp"
#include "pathology/designer.hpp"

namespace hysim::pathology {

//! One smoothed field, ring-major (index j·points + i), zero mean, max |x| = 1 (all zero if the
//! noise is constant). sigma = filter_length · points cells along phi, filter_length · rings along t;
//! at the two ends in t the truncated kernel is renormalised.
std::vector<double> smoothed_noise(std::uint32_t rings, std::uint32_t points, double filter_length, base::Rng& rng);

//! Sum over octaves k of a_k · x_k (octave k draws from sub-stream "octave/k" of `rng`): the
//! displacement relative to r(p), bounded by sum a_k.
std::vector<double> relative_displacement(std::uint32_t rings, std::uint32_t points,
                                          const std::vector<PerturbationOctave>& octaves, const base::Rng& rng);

}  // namespace hysim::pathology
