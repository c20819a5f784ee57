#include "plugins/sim/constraint_ledger.h"

#include <fmt/format.h>

#include <cmath>

#include "plugins/mujoco/chain.h"

namespace gymsim {

namespace {
constexpr double kTwoPi = 2 * M_PI;
}

ConstraintLedger::ConstraintLedger(const mjModel* m, int section_joint)
    : m_(copy_model(m)), actuation_(m), section_joint_(section_joint), limit_steps_(m->njnt, 0) {
  m_->opt.enableflags |= mjENBL_ENERGY;
  d_ = make_data(m_.get());
  const bool constraints = !(m->opt.disableflags & mjDSBL_CONSTRAINT);
  for (int j = 0; j < m->njnt; ++j)
    limits_ =
        limits_ || (constraints && m->jnt_limited[j] && !(m->opt.disableflags & mjDSBL_LIMIT));
  for (const std::string& line : nonsmooth_constraints(m))
    contacts_ = contacts_ || line.rfind("contacts", 0) == 0;
}

bool ConstraintLedger::needed(const mjModel* m) { return !nonsmooth_constraints(m).empty(); }

ConstraintLedger::Evaluation ConstraintLedger::evaluate(const Eigen::VectorXd& qpos,
                                                        const Eigen::VectorXd& qvel) {
  Eigen::Map<Eigen::VectorXd>(d_->qpos, m_->nq) = qpos;
  Eigen::Map<Eigen::VectorXd>(d_->qvel, m_->nv) = qvel;
  mju_zero(d_->ctrl, m_->nu);  // the energy and the rows do not depend on the input
  mj_forward(m_.get(), d_.get());
  Evaluation e;
  e.energy = d_->energy[0] + d_->energy[1];
  e.limit.assign(m_->njnt, 0);
  for (int i = 0; i < d_->nefc; ++i) {
    if (d_->efc_type[i] == mjCNSTR_LIMIT_JOINT) e.limit[d_->efc_id[i]] = 1;
    if (d_->efc_type[i] >= mjCNSTR_CONTACT_FRICTIONLESS) e.contact = true;
  }
  e.contact = e.contact || d_->ncon > 0;
  e.any = d_->nefc > 0;
  return e;
}

void ConstraintLedger::step(const MotionStep& s) {
  ++steps_;
  if (!have_start_) start_ = evaluate(s.qpos0, s.qvel0);
  have_start_ = true;
  Evaluation end = evaluate(s.qpos1, s.qvel1);
  for (int j = 0; j < m_->njnt; ++j) limit_steps_[j] += start_.limit[j] || end.limit[j];
  contact_steps_ += start_.contact || end.contact;
  if (start_.any || end.any) {
    const double h = s.t1 - s.t0;
    Eigen::VectorXd dq = s.qpos1 - s.qpos0;  // one coordinate per hinge
    dq[section_joint_] += kTwoPi * static_cast<double>(s.revolutions1 - s.revolutions0);
    double work = end.energy - start_.energy;
    for (int i = 0; i < actuation_.size(); ++i) work -= s.u[i] * dq[actuation_.joints()[i]];
    for (int j = 0; j < m_->nv; ++j) {
      const double b = m_->dof_damping[j];
      work += 0.5 * h * b * (s.qvel0[j] * s.qvel0[j] + s.qvel1[j] * s.qvel1[j]);
    }
    work_ += work;
  }
  start_ = std::move(end);
}

void ConstraintLedger::end(RunResult& r) {
  nlohmann::json& c = r.constraints;
  if (limits_) c["limit_steps"] = limit_steps_;
  if (contacts_) c["contact_steps"] = contact_steps_;
  c["work"] = work_;
  std::vector<std::string> acted;
  for (int j = 0; j < m_->njnt; ++j) {
    if (limit_steps_[j] > 0)
      acted.push_back(
          fmt::format("joint {}'s range limit on {} of {} steps", j + 1, limit_steps_[j], steps_));
  }
  if (contact_steps_ > 0)
    acted.push_back(fmt::format("contacts on {} of {} steps", contact_steps_, steps_));
  if (acted.empty()) return;
  std::string list = acted.front();
  for (size_t i = 1; i < acted.size(); ++i) list += ", " + acted[i];
  r.notes.push_back(fmt::format(
      "the model's constraints acted ({}) and did {:.6g} J of work: the motion is not the free "
      "chain's",
      list, work_));
}

}  // namespace gymsim
