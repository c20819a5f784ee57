// A run kept in memory: what RunFiles (sim/run_files.h) writes to trajectory.csv and
// sections.csv, the same values held as numbers, for callers that want arrays rather than files
// (the Python module, say).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plugins/sim/closed_loop.h"

namespace gymsim {

class RunRecord final : public RunObserver {
 public:
  // A chain of n links with nu = n - 1 inputs.
  explicit RunRecord(int n) : n_(n), nu_(n - 1) {}

  void begin(const std::vector<std::string>& section_log_names) override;
  void sample(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
              const Eigen::VectorXd& u, const Eigen::VectorXd& u_commanded,
              long revolutions) override;
  void section(const SectionRecord& record) override;

  int n() const { return n_; }
  int nu() const { return nu_; }
  // the trajectory samples: t, and row-major blocks of n (qpos, qvel) or nu (u, u_commanded)
  // values per sample, as trajectory.csv has them
  const std::vector<double>& t() const { return t_; }
  const std::vector<double>& qpos() const { return qpos_; }
  const std::vector<double>& qvel() const { return qvel_; }
  const std::vector<double>& u() const { return u_; }
  const std::vector<double>& u_commanded() const { return u_commanded_; }
  const std::vector<long>& revolutions() const { return revolutions_; }
  // the crossings, as sections.csv has them, and the names of their law's extra columns
  const std::vector<SectionRecord>& sections() const { return sections_; }
  const std::vector<std::string>& section_log_names() const { return log_names_; }

 private:
  int n_, nu_;
  std::vector<double> t_, qpos_, qvel_, u_, u_commanded_;
  std::vector<long> revolutions_;
  std::vector<SectionRecord> sections_;
  std::vector<std::string> log_names_;
};

}  // namespace gymsim
