// The overlay text of a video frame: time, revolutions, controller state, torques, last pulse,
// in two columns; one short column for pictures narrower than 640 pixels.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "plugins/control/controller.h"
#include "plugins/render/motion_sampler.h"
#include "plugins/render/offscreen_renderer.h"

namespace gymsim {

Overlay overlay_text(const mjModel* m, ControllerKind controller, const MotionState& s,
                     int width = 1280);

}  // namespace gymsim
