// The built-in resection demonstration (`--input demo`): the expert reference, closed loop like the
// inspection tour. It reads the simulation it drives (before each tick, so a replay of its
// recorded inputs is exact) and resects each pathology the way it is done: a myoma or a sessile
// polyp in strips with the loop electrode, each strip a pass drawn along the shaft over what is
// left, keeping off the wall and, for a myoma on a peduncle, keeping the peduncle until the rest
// is gone; a pedunculated polyp grasped at its head and pulled until its base tears. After each
// pathology the grasper takes the chips, which the outflow has drawn to the sheath, out through
// the cervix. At the end it checks haemostasis: every bleeder that would bleed at a lowered
// pressure is sealed with the loop's coagulation current. docs/resection.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/input.hpp"
#include "engine/resection.hpp"
#include "engine/simulation.hpp"

namespace hysim::engine {

class DemoInput final : public InputSource {
 public:
  explicit DemoInput(const Simulation& sim);
  TickInputs next(std::uint64_t tick, double t_s) override;
  std::string describe() const override { return "built-in resection demonstration"; }
  bool finished() const override { return finished_; }

 private:
  enum class Phase : std::uint8_t {
    choose,     // pick the next thing to do
    switch_to,  // press the switch until the wanted instrument is on
    retreat,    // loop in, scope back from the tissue
    approach,   // across to the next pass, still backed off
    move,       // drive the scope to the planned pose, pedal off
    cut_in,     // pedal on, loop out along the pass
    cut_out,    // pedal on, loop back
    grasp,      // close the jaws
    pull,       // a grasped polyp: draw back until its base tears
    withdraw,   // jaws closed, tip back into the cervical canal
    release,    // open the jaws in the canal
    settle,     // wait (chips drifting to the sheath)
    coagulate,  // the loop on a bleeder, the coagulation pedal held
    done,
  };
  struct Aim {
    double pitch_rad = 0, yaw_rad = 0, insertion_m = 0, extension_m = 0;
  };
  struct Pass {
    Aim start;
    double far_extension_m = 0;
  };

  //! The scope state that puts the point `ahead_m` beyond the instrument's end (loop centre or jaws)
  //! at target_m with the instrument out by extension_m.
  Aim aim_at(const Vec3& target_m, double extension_m, double ahead_m) const;
  bool plan_pass(const CutBody& body, Pass& pass);
  //! The lowest frame z the loop may reach on this body (the wall, a peduncle kept for last).
  double keep_z_m(const CutBody& body) const;
  //! Whether the pass of the loop from near to far (grid frame) would empty a layer of the body
  //! under more than a chip's worth of tissue, cutting it off its base.
  bool cuts_off_a_piece(const CutBody& body, const physics::LoopPose& near_local, const physics::LoopPose& far_local);
  bool drive_to(const Aim& aim, haptics::DeviceSample& s, double tolerance_scale = 1.0) const;
  double neck_z_m(const CutBody& body) const;
  //! The aim with the scope stood off from the tissue (see standoff_m_).
  Aim standing_off(const Aim& aim) const;
  //! The open bleeder to seal next: one that bleeds at the check pressure (nearest the loop first,
  //! at most kCoagTries tries each), or -1.
  int next_bleeder() const;

  const Simulation& sim_;
  bool trace_ = false;  // HYSIM_DEMO_TRACE set: each phase change is printed to stderr
  Phase phase_ = Phase::choose;
  Phase after_ = Phase::choose;  // what follows a settle or a switch
  Instrument wanted_ = Instrument::loop_electrode;
  std::size_t body_ = 0;  // the pathology being resected
  int raster_index_ = 0;  // next raster line to try
  int raster_count_ = 0;
  int raster_columns_ = 1;
  bool stalk_phase_ = false;                // a pedunculated body's head is done: its peduncle is cut now
  int depth_ = 0;                           // strips below the top (beyond the first) a raster may reach
  std::uint64_t raster_removed_start_ = 0;  // pathology cells removed when this raster began
  int futile_passes_ = 0;                   // passes in a row that removed nothing
  Vec3 raster_centre_m_{0, 0, 0};
  Vec3 raster_x_{1, 0, 0}, raster_y_{0, 1, 0};
  double raster_half_m_ = 0.0;
  double floor_z_m_ = -1e9;  // this raster's lowest reach (grid frame z)
  Pass pass_;
  physics::CutGrid scratch_;       // a pass tried out before it is made
  std::vector<double> necks_m_;    // per body: its peduncle's narrowest layer before any cut (grid frame z)
  double extension_m_ = 0.0;       // commanded extension (rate-limited here)
  double standoff_m_ = 0.0;        // scope held back (and instrument out) by this much
  double work_insertion_m_ = 0.0;  // where the scope works from, to come back after a withdrawal
  Aim work_aim_;
  Aim back_;                          // where a retreat goes
  std::uint64_t removed_before_ = 0;  // pathology cells removed when the pass began
  bool pressing_ = false;             // the switch button is down this tick
  double phase_start_s_ = 0.0;
  int collect_rounds_ = 0;
  std::array<std::uint8_t, kMaxBleeders> coag_tries_{};  // per bleeder: times the loop was put on it
  int bleeder_ = -1;                                     // the bleeder being sealed
  bool finished_ = false;
  double done_s_ = -1.0;
};

}  // namespace hysim::engine
