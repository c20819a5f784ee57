// The overlay text of a video frame, a few short lines for a corner of the picture: time,
// revolutions, the controller's state and (`torques`: unless an inset plots them) the torques, or
// for a law that acts at crossings its last pulse.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "plugins/control/controller.h"
#include "plugins/render/motion_sampler.h"
#include "plugins/render/offscreen_renderer.h"

namespace gymsim {

Overlay overlay_text(const mjModel* m, const Controller& controller, const MotionState& s,
                     bool torques = true);

}  // namespace gymsim
