#include "plugins/sim/run_files.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "plugins/base/atomic_file.h"

namespace gymsim {
namespace {

std::string header(const char* first, int n, int nu) {
  std::string h = first;
  for (int i = 1; i <= n; ++i) h += fmt::format(",q{}", i);
  for (int i = 1; i <= n; ++i) h += fmt::format(",qd{}", i);
  for (int i = n - nu + 1; i <= n; ++i) h += fmt::format(",u{}", i);
  return h;
}

void append(std::string& line, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) fmt::format_to(std::back_inserter(line), ",{}", v[i]);
}

// what a run directory holds: its files and their temporaries, and the folder of figures
// `gymsim plot` draws into it (its figures and theirs); the first entry that is none of these,
// relative to the run directory
std::string not_a_run_file(const std::filesystem::path& entry) {
  const std::string name = entry.filename().string();
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(std::filesystem::symlink_status(entry, ec));
  if (!folder) {
    for (const char* own : {"trajectory.csv", "sections.csv", "summary.json"})
      if (name == own || is_temporary_of(name, own)) return "";
    return name;
  }
  if (name != "figures") {
    if (is_temporary_of(name, "figures")) return "";  // plot's figures being written
    return name + "/";
  }
  std::vector<std::filesystem::path> figures;
  for (std::filesystem::directory_iterator it(entry, ec), end; !ec && it != end; it.increment(ec))
    figures.push_back(it->path());
  if (ec) return name + "/ (" + ec.message() + ")";
  std::sort(figures.begin(), figures.end());
  for (const std::filesystem::path& f : figures) {
    const std::string figure = f.filename().string();
    bool own = false;
    for (const std::string& plotted : run_figure_names())
      own |= figure == plotted || is_temporary_of(figure, plotted);
    if (!own || !std::filesystem::is_regular_file(std::filesystem::symlink_status(f, ec)))
      return name + "/" + figure;
  }
  return "";
}

}  // namespace

const std::vector<std::string>& run_figure_names() {
  static const std::vector<std::string> names{"phase.png", "inputs.png", "period.png",
                                              "poincare.png", "composite.png"};
  return names;
}

RunFiles::RunFiles(const std::string& dir, int n, bool commanded)
    : dir_(dir, not_a_run_file), n_(n), nu_(n - 1), commanded_(commanded) {
  trajectory_ = std::make_unique<AtomicFile>(dir_.staging() + "/trajectory.csv",
                                             dir_.path() + "/trajectory.csv");
  sections_ =
      std::make_unique<AtomicFile>(dir_.staging() + "/sections.csv", dir_.path() + "/sections.csv");
}

void RunFiles::begin(const std::vector<std::string>& section_log_names) {
  std::string commanded;
  for (int i = n_ - nu_ + 1; commanded_ && i <= n_; ++i) commanded += fmt::format(",u{}_cmd", i);
  trajectory_->write(header("t", n_, nu_) + ",revolutions" + commanded + "\n");
  std::string extra;
  for (const std::string& name : section_log_names) extra += "," + name;
  sections_->write(header("k,t", n_, nu_) + ",step_norm,active,saturated" + extra + "\n");
}

void RunFiles::sample(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
                      const Eigen::VectorXd& u, const Eigen::VectorXd& u_commanded,
                      long revolutions) {
  line_.clear();
  fmt::format_to(std::back_inserter(line_), "{}", t);
  append(line_, qpos);
  append(line_, qvel);
  append(line_, u);
  fmt::format_to(std::back_inserter(line_), ",{}", revolutions);
  if (commanded_) append(line_, u_commanded);
  line_ += "\n";
  trajectory_->write(line_);
}

void RunFiles::section(const SectionRecord& r) {
  line_.clear();
  fmt::format_to(std::back_inserter(line_), "{},{}", r.k, r.t);
  append(line_, r.qpos);
  append(line_, r.qvel);
  append(line_, r.u);
  if (std::isfinite(r.step_norm)) {
    fmt::format_to(std::back_inserter(line_), ",{},{}", r.step_norm, r.active ? 1 : 0);
  } else {
    fmt::format_to(std::back_inserter(line_), ",,{}", r.active ? 1 : 0);
  }
  line_ += r.saturated ? ",1" : ",0";
  for (Eigen::Index i = 0; i < r.log.size(); ++i) {
    if (std::isfinite(r.log[i])) {
      fmt::format_to(std::back_inserter(line_), ",{}", r.log[i]);
    } else {
      line_ += ",";
    }
  }
  line_ += "\n";
  sections_->write(line_);
}

void RunFiles::commit(const nlohmann::json& summary) {
  trajectory_->commit();
  sections_->commit();
  AtomicFile s(dir_.staging() + "/summary.json", dir_.path() + "/summary.json");
  s.write(summary.dump(2) + "\n");
  s.commit();
  dir_.commit();
}

}  // namespace gymsim
