// Stepping: step(model, state, dt) advances one tick of dt (0.25-2 ms) in as many substeps as the
// model's stable substep needs, with contact, pressure and explosion recovery; advance() is the raw
// integrator (fixed substep, no tick logic) the analytic tests drive. Neither allocates.
#pragma once

#include <cstddef>

#include "physics/model.hpp"
#include "physics/state.hpp"

namespace hysim::physics {

//! Pascal per millimetre of mercury [Pa/mmHg] (user-facing pressures are in mmHg).
inline constexpr double kPaPerMmHg = 133.322387415;
inline double mmhg_to_pa(double mmhg) { return mmhg * kPaPerMmHg; }

//! Awake ticks at rest in a row before the scene sleeps [-] (SolverOptions::sleep_speed_m_s).
inline constexpr int kSleepTicks = 20;

//! After a restored tick the tissue takes a quarter of the contact loads, at least kMinLoadScale of them,
//! and each good tick grows the share by kLoadRecovery until it is whole again [-].
inline constexpr double kMinLoadScale = 1.0 / 256.0;
inline constexpr double kLoadRecovery = 1.1;

//! One tick of dt [s]. On a NaN or a node faster than options.max_speed_m_s the tick is undone:
//! x, v return to the start of the tick, state.blowups counts it, the device force is zero, and the
//! tissue's share of the contact loads drops (State::contact_load_scale).
StepStatus step(const Model& model, State& state, double dt_s, StepProfile* profile = nullptr);
//! One tick of the model's nominal tick.
inline StepStatus step(const Model& model, State& state) { return step(model, state, model.options.tick_s); }

//! `count` raw substeps of h [s] with the model's integrator (forces: springs, pressure, gravity,
//! damping, the contact forces set up for this tick). Returns false if a node went bad (not undone).
bool advance(const Model& model, State& state, double h_s, std::size_t count);

//! Adds every internal and load force at the current x, v to state.f (after zeroing it).
void compute_forces(const Model& model, State& state);

//! Kinetic (effective masses) + spring + gravity (physical masses) energy [J].
double energy(const Model& model, const State& state);
//! Total momentum with the effective masses [kg·m/s].
Vec3 momentum(const Model& model, const State& state);
//! Volume enclosed by the pressure triangles [m^3] (positive when their normals point out of the cavity).
double enclosed_volume(const Model& model, const State& state);

}  // namespace hysim::physics
