// Draws one flight: the MuJoCo scene of the vehicle (as dualhex-sim flies it) plus the
// renderer's decorations -- spinning propeller blades, the reference path, a fading trail
// of the flown path -- and a HUD, into RGB images. The thrust arrows are not the renderer's:
// the vehicle plugin's visualize callback adds them inside mjv_updateScene (0.05 m per N,
// plugin/include/dualhex/plugin/thrust_arrows.h).
//
// Visual only: the simulation's mjData is never written. Each frame copies it into a scratch
// mjData and runs mj_forward there, so the picture and the HUD show the state at the frame's
// time. The scratch mjData is made by mj_makeData of the simulation's model, so it has its
// own plugin instances (the visualize callback reads them); mj_copyData copies the plugin
// state and, through the plugin's copy callback, its per-mjData settings. Nothing is shared
// with the flight's mjData, so drawing cannot change the flight.
// Renderer-side state (propeller angles, the trail) is updated by observe_step() after
// every physics step.
#pragma once

#include <array>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "render/gl_context.h"
#include "runner/simulation.h"

namespace dualhex::render {

enum class Preset { kFast, kHigh };

struct RenderSettings {
  int width = 1280, height = 720;  // pixels
  Preset preset = Preset::kFast;
  // "fixed" (free camera aimed at the reference path's centre), or a model camera's name
  // ("chase", "top", "side", ...).
  std::string camera = "chase";
  double trail_s = 3.0;            // length of the flown-path trail, simulated seconds
  double trail_sample_s = 0.02;    // one trail point per this much simulated time
  // The plugin draws the arrows (its scale is fixed, 0.05 m per N); false hides them by
  // turning off the rotors' actuator group in mjvOption, which the plugin honours.
  bool thrust_arrows = true;
};

// Whether settings.camera names something this model can show; *error lists the choices.
bool camera_available(const mjModel* m, const std::string& camera, std::string* error);

class FlightRenderer {
 public:
  // Builds the GL context and the scene for sim's model. nullptr and *error on failure.
  static std::unique_ptr<FlightRenderer> create(const runner::Simulation& sim, const RenderSettings& settings,
                                                std::string* error);
  ~FlightRenderer();
  FlightRenderer(const FlightRenderer&) = delete;
  FlightRenderer& operator=(const FlightRenderer&) = delete;

  // After every physics step: advances the propeller angles and the trail.
  void observe_step(const runner::Simulation& sim);
  // Renders the current state into *rgb (width*height*3, rows top to bottom).
  void render(const runner::Simulation& sim, std::vector<unsigned char>* rgb);

 private:
  struct Readout;  // what the HUD shows
  FlightRenderer() = default;
  Readout readout(const runner::Simulation& sim) const;
  mjvGeom* add_geom();  // nullptr when the scene is full
  double line_width_px() const;
  void add_reference_path();
  void add_trail();
  void add_propellers();
  void follow_with_sun();
  void planes_cast_no_shadow();
  void draw_hud(const Readout& r, const runner::Simulation& sim);

  RenderSettings settings_;
  mjModel* vis_model_ = nullptr;  // copy of the simulation's model with the visual options set
  mjData* scratch_ = nullptr;     // copy of the simulation's data, forwarded for drawing
  std::unique_ptr<OffscreenGl> gl_;
  mjvScene scene_;
  bool scene_made_ = false;
  mjvCamera camera_;
  mjvOption option_;

  struct Rotor {
    int actuator = -1, act_adr = -1, site = -1, prop_geom = -1;
    double spin_sign = 1.0;   // +1 spins about +z of its site (counter-clockwise from above)
    double radius_m = 0.05;
    double angle_rad = 0.0;   // visual blade angle: integral of the rotor speed, mod 2 pi
  };
  std::array<Rotor, 6> rotors_;
  int fuselage_body_ = -1;
  std::vector<std::array<double, 3>> reference_path_;      // the reference over the run
  std::vector<std::array<double, 6>> reference_segments_;  // its distinct segments (from, to)
  std::deque<std::array<double, 3>> trail_;
  double next_trail_t_ = 0.0;
};

}  // namespace dualhex::render
