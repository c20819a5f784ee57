// The files of a run directory: trajectory.csv, sections.csv, summary.json. The directory is
// built under a temporary name and published whole by commit(), replacing the old run as one
// (base/atomic_file.h); a run that fails or is killed leaves the old directory as it was.
// RunFiles observes the closed loop (sim/closed_loop.h) and writes the CSVs as it goes.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "plugins/base/atomic_file.h"
#include "plugins/sim/closed_loop.h"

namespace gymsim {

// The figures `gymsim plot` draws into a run directory's figures/ (tools/plot.py's FIGURES; a
// test holds the two lists equal): a run directory holding anything else is not replaced.
const std::vector<std::string>& run_figure_names();

class RunFiles final : public RunObserver {
 public:
  // Throws std::runtime_error if it cannot write DIR, or DIR exists and holds files other than
  // a run's (its CSVs, summary.json and figures/). A chain of n
  // links has inputs u2..un (the joint torques applied); `commanded` adds u2_cmd..un_cmd after
  // the revolutions, what the law commanded (for a model with actuator limits).
  RunFiles(const std::string& dir, int n, bool commanded);

  void begin(const std::vector<std::string>& section_log_names) override;
  void sample(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
              const Eigen::VectorXd& u, const Eigen::VectorXd& u_commanded,
              long revolutions) override;
  void section(const SectionRecord& record) override;

  // Finishes the CSVs, writes summary.json and publishes the directory.
  void commit(const nlohmann::json& summary);

 private:
  AtomicDirectory dir_;  // first member: destroyed after the files in it
  int n_, nu_;
  bool commanded_;
  std::unique_ptr<AtomicFile> trajectory_, sections_;
  std::string line_;
};

}  // namespace gymsim
