// Quasi-static solver of a spring network: the equilibrium of springs (rest lengths, stiffnesses)
// with some nodes held fixed, by nonlinear Gauss-Seidel (each free node moves to the minimiser of
// its springs' energy with the springs' current directions; the energy never increases). Fusion
// relaxes its zero-length rim springs and the collision corrections with it (paper section 4);
// step() integrates the session's springs dynamically. Knows nothing of meshes.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "physics/model.hpp"

namespace hysim::physics {

struct SpringNetwork {
  std::vector<Vec3> position_m;     //!< [m] node positions, relaxed in place
  std::vector<std::uint8_t> fixed;  //!< 1 = held
  struct Spring {
    std::uint32_t a, b;
    double rest_m;     //!< [m]
    double k_n_per_m;  //!< [N/m] > 0
  };
  std::vector<Spring> springs;
};

struct RelaxResult {
  int iterations = 0;        //!< sweeps done
  double residual_n = 0.0;   //!< largest net spring force on a free node at the end [N]
  double last_step_m = 0.0;  //!< largest node move of the last sweep [m]
  bool abandoned = false;    //!< `abandon` said stop before convergence
};

//! Sweeps until no node moves more than tolerance_m in a sweep, or max_iterations. `abandon`, when
//! given, is asked every `check_every` sweeps and at the end whether the state is already
//! unacceptable (a fold, say): then the sweeps stop early with `abandoned` set.
RelaxResult relax(SpringNetwork& network, int max_iterations, double tolerance_m,
                  const std::function<bool()>& abandon = {}, int check_every = 10);

//! Largest net force on a free node [N].
double max_free_force(const SpringNetwork& network);

}  // namespace hysim::physics
