// Live plots over a video frame, drawn with MuJoCo's own figures (mjvFigure and mjr_figure, as
// MuJoCo's `simulate` draws them):
//
//   step_norm  |x(k) - x(k-1)| per section crossing, on a log axis (log10 plotted)
//   torques    the joint torques over the last seconds, one line per actuated joint
//   a signal   a number the controller shows (control/controller.h: a distance to its target,
//              say) over the run, after each of the law's outputs
//
// The data are the run's own: InsetData watches the loop (a RunObserver) and keeps each section
// record's step_norm (the values sections.csv gets), the torque applied over every step and the
// controller's signals after each of its law's outputs (every step for a step law, every
// crossing for a section law). A frame shows what happened up to its time.
// The insets sit in the picture's corners, outside the circle the chain sweeps (the camera
// frames it in the centre); the text block takes the top-left corner.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plugins/control/controller.h"
#include "plugins/render/motion_sampler.h"
#include "plugins/render/offscreen_renderer.h"
#include "plugins/scenario/scenario.h"
#include "plugins/sim/closed_loop.h"

namespace gymsim {

// One inset: step_norm, torques, or the controller's signal number `signal`.
struct Plot {
  enum class Kind { step_norm, torques, signal };
  Kind kind = Kind::step_norm;
  size_t signal = 0;  // index in Controller::signals() (Kind::signal)
  bool operator==(const Plot& o) const { return kind == o.kind && signal == o.signal; }
};

// The plots of `list` for a run of `controller` on `scenario`: "step_norm,torques,distance" (a
// signal by its name), "none" (no plot) or "auto": step_norm for a run whose law acts at
// crossings or has none (they cross the section once per revolution), torques for a run with
// a law, and every signal of the controller. Throws FieldError (`plots`) for an unknown or
// repeated name, or a plot that does not apply (a signal the controller does not show, torques
// on a chain of one link).
std::vector<Plot> plots_for(const std::string& list, const Scenario& scenario,
                            const Controller& controller);
// what `list` may name, for help texts: step_norm, torques and every module's signals
std::string plot_names();
// Throws FieldError (`plots`) for a name in `list` that is no plot of any controller, or a
// repeated one (whether a plot applies to the run is plots_for's to say).
void check_plots(const std::string& list);

// What the insets plot, kept from the run.
class InsetData final : public RunObserver {
 public:
  struct Point {
    double x = 0, y = 0;
  };
  // nu actuated joints (q2..qn); the controller's signals are kept (it must outlive this)
  InsetData(int nu, const Controller& controller);

  void step(const MotionStep& step) override;
  void section(const SectionRecord& record) override;
  void law_output(const StepState& state, const StepCommand& command) override;

  // (k, step_norm) of crossings 1..sections with a step_norm (not the first), the last
  // `max_points` of them
  std::vector<Point> step_norm(long sections, size_t max_points) const;
  // (time, torque of actuated joint j) over [t - window, t]: per bin of `bins`, the smallest and
  // the largest torque held in it (the largest first), both at the bin's middle (a pulse
  // shorter than a bin stays)
  std::vector<Point> torques(int j, double t, double window, int bins) const;
  // (time, signal i of the controller) over [0, t], per bin its smallest and largest value, as
  // torques()
  std::vector<Point> signal(size_t i, double t, int bins) const;

  long crossings() const { return static_cast<long>(norm_k_.size()); }

 private:
  void keep_signals(double t);

  int nu_;
  const Controller& controller_;
  std::vector<double> norm_k_, norm_;    // per crossing: k, step_norm (NaN for the first)
  std::vector<double> step_t_, step_u_;  // per step: its start, its torques (nu each)
  // per signal, per law output with a finite value: its time and value
  std::vector<std::vector<double>> signal_t_, signal_;
};

// The corners of a picture, in pixels from its bottom left (OpenGL's): the text block's and the
// insets' (top right, bottom right, bottom left), each as large as fits outside the circle the
// chain sweeps (its reach, framed with `margin`, RenderSettings).
struct InsetLayout {
  mjrRect text;
  std::array<mjrRect, 3> plots;
};
InsetLayout inset_layout(int width, int height, double margin);

// The figures of a video (or a still): fed by their InsetData, drawn in the overlay.
class Insets {
 public:
  // Throws FieldError (`plots`) for a plot that does not apply (plots_for).
  Insets(const Scenario& scenario, const Controller& controller, const std::string& plots,
         const RenderSettings& render, double torque_window);

  RunObserver* observer() { return &data_; }
  const std::vector<Plot>& plots() const { return plots_; }
  const InsetData& data() const { return data_; }
  // The figures at state.t into `overlay`, and its text into the top-left corner
  void add_to(const MotionState& state, Overlay& overlay);
  // the figure of plots()[i] as last filled
  const mjvFigure& figure(size_t i) const { return *figures_[i]; }

 private:
  void fill(Plot plot, const MotionState& state, mjvFigure& figure) const;

  const Controller& controller_;
  std::vector<Plot> plots_;
  InsetData data_;
  InsetLayout layout_;
  std::vector<std::unique_ptr<mjvFigure>> figures_;  // per plot (large: allocated once)
  double window_;
  int bins_;
  bool compact_;  // no x labels, fewer ticks
  int ticks_;     // at most, per axis
  std::vector<std::string> joint_names_;
};

}  // namespace gymsim
