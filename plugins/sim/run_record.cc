#include "plugins/sim/run_record.h"

namespace gymsim {
namespace {

void append(std::vector<double>& to, const Eigen::VectorXd& v) {
  to.insert(to.end(), v.data(), v.data() + v.size());
}

}  // namespace

void RunRecord::begin(const std::vector<std::string>& section_log_names) {
  log_names_ = section_log_names;
}

void RunRecord::sample(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
                       const Eigen::VectorXd& u, const Eigen::VectorXd& u_commanded,
                       long revolutions) {
  t_.push_back(t);
  append(qpos_, qpos);
  append(qvel_, qvel);
  append(u_, u);
  append(u_commanded_, u_commanded);
  revolutions_.push_back(revolutions);
}

void RunRecord::section(const SectionRecord& record) { sections_.push_back(record); }

}  // namespace gymsim
