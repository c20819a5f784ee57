#include "plugins/render/insets.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "plugins/base/field_error.h"
#include "plugins/base/text.h"
#include "plugins/control/registry.h"

namespace gymsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr size_t kMaxCrossings = mjMAXLINEPNT;  // the step_norm line's points
constexpr float kLine[][3] = {{0.35f, 0.75f, 1}, {0.5f, 0.95f, 0.45f}, {1, 0.8f, 0.3f},
                              {1, 0.5f, 0.8f},   {0.8f, 0.8f, 0.8f},   {0.6f, 0.6f, 1}};
constexpr float kNormLine[3] = {1, 0.62f, 0.25f};
constexpr int kCompact = 200;  // insets shorter than this [pixels] are compact

// One axis of a figure: its range and ticks (mjr_figure spaces them evenly over the range).
struct Axis {
  double lo = 0, hi = 1, step = 1;
  int ticks = 2;
};

// [lo, hi] widened to multiples of a step of 1, 2, 2.5 (from 25 up) or 5 times a power of ten,
// at least `min_step`, with at most `max_ticks` ticks
Axis nice_axis(double lo, double hi, int max_ticks, double min_step) {
  if (!(hi > lo)) hi = lo + min_step;
  for (double decade = std::pow(10.0, std::floor(std::log10(min_step)));; decade *= 10) {
    for (const double mantissa : {1.0, 2.0, 2.5, 5.0}) {
      const double step = mantissa * decade;
      if (step < min_step * (1 - 1e-9) || (mantissa == 2.5 && decade < 10)) continue;
      Axis a{std::floor(lo / step) * step, std::ceil(hi / step) * step, step, 0};
      a.ticks = static_cast<int>(std::lround((a.hi - a.lo) / step)) + 1;
      if (a.ticks <= max_ticks) return a;
    }
  }
}

// the tick label format for an axis: as many decimals as its step needs
std::string tick_format(double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return fmt::format("%.{}f", decimals);
}

void set_axis(mjvFigure& f, int axis, const Axis& a, const std::string& format) {
  f.range[axis][0] = static_cast<float>(a.lo);
  f.range[axis][1] = static_cast<float>(a.hi);
  f.gridsize[axis] = std::max(2, a.ticks);
  std::snprintf(axis ? f.yformat : f.xformat, sizeof f.xformat, "%s", format.c_str());
}

// decades that hold the values (log10 of them), at least one
Axis decades(const std::vector<InsetData::Point>& points, int max_ticks) {
  double lo = kInf, hi = -kInf;
  for (const InsetData::Point& p : points) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  if (points.empty()) lo = -8, hi = 0;
  return nice_axis(std::floor(lo), std::max(std::ceil(hi), std::floor(lo) + 1), max_ticks, 1);
}

// log10 of each y (floored at 1e-300), for a log axis
std::vector<InsetData::Point> log_y(std::vector<InsetData::Point> points) {
  for (InsetData::Point& p : points) p.y = std::log10(std::max(p.y, 1e-300));
  return points;
}

void set_line(mjvFigure& f, int line, const std::vector<InsetData::Point>& points, double x0 = 0) {
  const int n = static_cast<int>(std::min<size_t>(points.size(), mjMAXLINEPNT));
  const size_t first = points.size() - static_cast<size_t>(n);
  for (int i = 0; i < n; ++i) {
    f.linedata[line][2 * i] = static_cast<float>(points[first + i].x - x0);
    f.linedata[line][2 * i + 1] = static_cast<float>(points[first + i].y);
  }
  f.linepnt[line] = n;
}

// the dark, translucent look of MuJoCo's own overlay, lines scaled with the picture
void style(mjvFigure& f, const char* title, const char* xlabel, int height) {
  mjv_defaultFigure(&f);
  const float figure[4] = {0, 0, 0, 0.5f}, pane[4] = {0, 0, 0, 0.3f}, legend[4] = {0, 0, 0, 0.4f};
  std::copy(figure, figure + 4, f.figurergba);
  std::copy(pane, pane + 4, f.panergba);
  std::copy(legend, legend + 4, f.legendrgba);
  f.textrgb[0] = f.textrgb[1] = f.textrgb[2] = 1;
  f.gridrgb[0] = f.gridrgb[1] = f.gridrgb[2] = 0.45f;
  f.gridwidth = 1;
  f.linewidth = height >= 600 ? 2.0f : 1.5f;
  f.flg_ticklabel[0] = f.flg_ticklabel[1] = 1;
  f.flg_extend = 0;
  std::snprintf(f.title, sizeof f.title, "%s", title);
  std::snprintf(f.xlabel, sizeof f.xlabel, "%s", xlabel);
}

// Per bin of [a, b]: the smallest and largest value of the signal held at `values` from each of
// `times` on, both at the bin's middle; bins before the first time are left out.
template <class Value>
std::vector<InsetData::Point> envelope(const std::vector<double>& times, const Value& value,
                                       double a, double b, int bins) {
  std::vector<InsetData::Point> out;
  if (times.empty() || !(b > a) || bins < 1) return out;
  const double width = (b - a) / bins;
  // the sample in effect at a (or the first one after it)
  size_t i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), a) - times.begin());
  if (i > 0) --i;
  for (int bin = 0; bin < bins; ++bin) {
    const double lo = a + bin * width, hi = bin + 1 == bins ? b : lo + width;
    if (times[i] >= hi) continue;
    double least = value(i), most = least;
    for (; i + 1 < times.size() && times[i + 1] < hi; ++i) {
      least = std::min(least, value(i + 1));
      most = std::max(most, value(i + 1));
    }
    out.push_back({lo + 0.5 * width, most});
    out.push_back({lo + 0.5 * width, least});
  }
  return out;
}

// The largest box (w, h) in a corner, `gap` from the picture's edges and from the other box on
// its side, outside the circle of radius r about the centre, with w / h in [0.5, 1.25].
std::pair<int, int> corner_box(int width, int height, double r, int gap) {
  const double cx = 0.5 * width - gap, cy = 0.5 * height - gap;  // corner to centre, less a gap
  double best = 0;
  std::pair<int, int> box{0, 0};
  for (int w = 16; w <= cx - 0.5 * gap; w += 2) {
    const double dx = cx - w;
    double h = std::min(cy - 0.5 * gap, 1.25 * w);
    if (dx < r) h = std::min(h, cy - std::sqrt(r * r - dx * dx));
    if (h < 0.5 * w || w * h <= best) continue;
    best = w * h;
    box = {w, static_cast<int>(h)};
  }
  return box;
}

}  // namespace

std::vector<Plot> plots_for(const std::string& list, const Scenario& scenario,
                            const Controller& controller) {
  const std::vector<ControllerSignal>& signals = controller.signals();
  const std::string all = trim(list);
  std::vector<Plot> plots;
  if (all == "auto") {
    if (!controller.has_law() || controller.acts_at_sections())
      plots.push_back({Plot::Kind::step_norm});
    if (controller.has_law() && scenario.chain.n > 1) plots.push_back({Plot::Kind::torques});
    for (size_t i = 0; i < signals.size(); ++i) plots.push_back({Plot::Kind::signal, i});
    return plots;
  }
  if (all == "none") return plots;
  for (const std::string& item : split(all, ',')) {
    const std::string name = trim(item);
    Plot p;
    if (name == "step_norm") {
      p = {Plot::Kind::step_norm};
    } else if (name == "torques") {
      if (scenario.chain.n < 2)
        throw FieldError("plots", "'torques': the chain has no actuated joint");
      p = {Plot::Kind::torques};
    } else {
      const auto known =
          std::find_if(signals.begin(), signals.end(),
                       [&](const ControllerSignal& s) { return s.spec.name == name; });
      if (known == signals.end()) {
        std::string shown;
        for (const ControllerSignal& s : signals) shown += ", " + s.spec.name;
        throw FieldError("plots",
                         fmt::format("'{}' is not a plot of this run: expected a comma list "
                                     "of step_norm, torques{} (the signals {} shows), or "
                                     "none or auto",
                                     name, shown, controller.title()));
      }
      p = {Plot::Kind::signal, static_cast<size_t>(known - signals.begin())};
    }
    if (std::find(plots.begin(), plots.end(), p) != plots.end())
      throw FieldError("plots", "'" + name + "' is listed twice");
    plots.push_back(p);
  }
  return plots;
}

std::string plot_names() {
  std::string names = "step_norm (per crossing), torques (the last seconds)";
  for (const ControllerModule* m : controller_modules()) {
    for (const SignalSpec& s : m->signals) names += fmt::format(", {} ({})", s.name, s.doc);
  }
  return names;
}

void check_plots(const std::string& list) {
  const std::string all = trim(list);
  if (all == "auto" || all == "none") return;
  std::vector<std::string> known = {"step_norm", "torques"}, seen;
  for (const ControllerModule* m : controller_modules()) {
    for (const SignalSpec& s : m->signals) known.push_back(s.name);
  }
  for (const std::string& item : split(all, ',')) {
    const std::string name = trim(item);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw FieldError("plots", fmt::format("'{}': expected a comma list of {}, or none or auto",
                                            name, fmt::join(known, ", ")));
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end())
      throw FieldError("plots", "'" + name + "' is listed twice");
    seen.push_back(name);
  }
}

InsetData::InsetData(int nu, const Controller& controller)
    : nu_(nu),
      controller_(controller),
      signal_t_(controller.signals().size()),
      signal_(controller.signals().size()) {}

void InsetData::step(const MotionStep& step) {
  step_t_.push_back(step.t0);
  for (int j = 0; j < nu_; ++j) step_u_.push_back(j < step.u.size() ? step.u[j] : 0.0);
}

void InsetData::keep_signals(double t) {
  const std::vector<ControllerSignal>& signals = controller_.signals();
  for (size_t i = 0; i < signals.size(); ++i) {
    const double v = signals[i].value();
    if (!std::isfinite(v)) continue;
    signal_t_[i].push_back(t);
    signal_[i].push_back(v);
  }
}

void InsetData::section(const SectionRecord& record) {
  norm_k_.push_back(static_cast<double>(record.k));
  norm_.push_back(record.step_norm);
  if (controller_.acts_at_sections()) keep_signals(record.t);
}

void InsetData::law_output(const StepState& state, const StepCommand&) { keep_signals(state.t); }

std::vector<InsetData::Point> InsetData::step_norm(long sections, size_t max_points) const {
  const size_t n = std::min(norm_.size(), static_cast<size_t>(std::max(0L, sections)));
  std::vector<Point> points;
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(norm_[i])) points.push_back({norm_k_[i], norm_[i]});
  if (points.size() > max_points) points.erase(points.begin(), points.end() - max_points);
  return points;
}

std::vector<InsetData::Point> InsetData::torques(int j, double t, double window, int bins) const {
  if (j < 0 || j >= nu_) return {};
  const auto u = [&](size_t i) { return step_u_[i * static_cast<size_t>(nu_) + j]; };
  return envelope(step_t_, u, t - window, t, bins);
}

std::vector<InsetData::Point> InsetData::signal(size_t i, double t, int bins) const {
  const std::vector<double>& v = signal_[i];
  return envelope(
      signal_t_[i], [&](size_t k) { return v[k]; }, 0.0, t, bins);
}

InsetLayout inset_layout(int width, int height, double margin) {
  const int gap = std::max(4, static_cast<int>(std::lround(0.01 * std::min(width, height))));
  // the chain's reach in pixels (RenderSettings::margin), with room for the links' width
  const double r = 1.08 * 0.5 * std::min(width, height) / margin + gap;
  const auto [w, h] = corner_box(width, height, r, gap);
  InsetLayout l;
  l.text = {gap, height - gap - h, w, h};
  l.plots = {mjrRect{width - gap - w, height - gap - h, w, h}, mjrRect{width - gap - w, gap, w, h},
             mjrRect{gap, gap, w, h}};
  return l;
}

Insets::Insets(const Scenario& scenario, const Controller& controller, const std::string& plots,
               const RenderSettings& render, double torque_window)
    : controller_(controller),
      plots_(plots_for(plots, scenario, controller)),
      data_(scenario.chain.n - 1, controller),
      layout_(inset_layout(render.width, render.height, render.margin)),
      window_(torque_window),
      bins_(std::clamp(layout_.plots[0].width / 2, 8, mjMAXLINEPNT / 2)),
      compact_(layout_.plots[0].height < kCompact),
      ticks_(compact_ ? 3 : 5) {
  for (int j = 2; j <= scenario.chain.n; ++j) joint_names_.push_back(fmt::format("u{}", j));
  for (const Plot p : plots_) {
    figures_.push_back(std::make_unique<mjvFigure>());
    mjvFigure& f = *figures_.back();
    // a small inset has no room for an x label: the title says what x is
    const char* const titles[][2] = {{"step norm |x(k) - x(k-1)|", "torque [N m]"},
                                     {"step norm", "torque [N m]"}};
    const char* const xlabels[] = {"crossing k", "t - now [s]", "t [s]"};
    const int i = static_cast<int>(p.kind);
    std::string title;
    if (p.kind == Plot::Kind::signal) {
      const SignalSpec& spec = controller.signals()[p.signal].spec;
      title = compact_ ? spec.short_title : spec.title;
    } else {
      title = titles[compact_][i];
    }
    style(f, title.c_str(), compact_ ? "" : xlabels[i], render.height);
  }
}

void Insets::fill(Plot plot, const MotionState& state, mjvFigure& f) const {
  if (plot.kind == Plot::Kind::step_norm) {
    const std::vector<InsetData::Point> points =
        log_y(data_.step_norm(state.sections, kMaxCrossings));
    set_line(f, 0, points);
    std::copy(kNormLine, kNormLine + 3, f.linergb[0]);
    const double k = points.empty() ? 1 : points.back().x;
    set_axis(f, 0, nice_axis(0, std::max(k, 1.0), ticks_, 1), "%.0f");
    set_axis(f, 1, decades(points, ticks_ + 1), "1e%.0f");
  } else if (plot.kind == Plot::Kind::torques) {
    double most = 0;
    for (int j = 0; j < static_cast<int>(joint_names_.size()) && j < mjMAXLINE; ++j) {
      const std::vector<InsetData::Point> points = data_.torques(j, state.t, window_, bins_);
      for (const InsetData::Point& p : points) most = std::max(most, std::abs(p.y));
      set_line(f, j, points, state.t);
      std::copy(kLine[j % 6], kLine[j % 6] + 3, f.linergb[j]);
      std::snprintf(f.linename[j], sizeof f.linename[j], "%s", joint_names_[j].c_str());
    }
    f.flg_legend = 1;
    const Axis x = nice_axis(-window_, 0, ticks_, 1e-3);
    set_axis(f, 0, x, tick_format(x.step));
    const Axis y = nice_axis(-std::max(most, 1e-3), std::max(most, 1e-3), ticks_, 1e-3);
    set_axis(f, 1, y, tick_format(y.step));
  } else {
    const bool log = controller_.signals()[plot.signal].spec.log_axis;
    std::vector<InsetData::Point> points = data_.signal(plot.signal, state.t, bins_);
    if (log) points = log_y(points);
    set_line(f, 0, points);
    std::copy(kLine[2], kLine[2] + 3, f.linergb[0]);
    const Axis x = nice_axis(0, std::max(state.t, 1.0), ticks_, 1);
    set_axis(f, 0, x, tick_format(x.step));
    if (log) {
      set_axis(f, 1, decades(points, ticks_ + 1), "1e%.0f");
    } else {
      double lo = kInf, hi = -kInf;
      for (const InsetData::Point& q : points) lo = std::min(lo, q.y), hi = std::max(hi, q.y);
      if (points.empty()) lo = 0, hi = 1;
      const Axis y = nice_axis(lo, hi, ticks_, 1e-3);
      set_axis(f, 1, y, tick_format(y.step));
    }
  }
}

void Insets::add_to(const MotionState& state, Overlay& overlay) {
  overlay.text_box = layout_.text;
  for (size_t i = 0; i < plots_.size(); ++i) {
    fill(plots_[i], state, *figures_[i]);
    if (compact_) figures_[i]->gridsize[0] = 2;  // x ticks at the ends only: no room for more
    // in the order listed: top right, bottom right, bottom left
    overlay.figures.emplace_back(layout_.plots[i], figures_[i].get());
  }
}

}  // namespace gymsim
