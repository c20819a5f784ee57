#include "plugins/control_binding.h"

#include <memory>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>
#include <unordered_map>

namespace gymsim {
namespace {

struct Registry {
  std::shared_mutex mutex;
  std::unordered_map<const mjData*, ControlLaw> laws;
};

Registry& registry() {
  static Registry r;
  return r;
}

// the trampoline: dispatch to the law registered for d; leave ctrl alone otherwise
void control_trampoline(const mjModel* /*m*/, mjData* d) {
  // the law runs under the shared lock, so unregistering waits for calls in flight
  Registry& r = registry();
  std::shared_lock lock(r.mutex);
  auto it = r.laws.find(d);
  if (it == r.laws.end()) return;
  it->second(d->time, d->qpos, d->qvel, d->ctrl);
}

}  // namespace

ControlBinding::ControlBinding(const mjData* d, ControlLaw law) : d_(d) {
  if (!law) throw std::invalid_argument("ControlBinding: empty control law");
  static std::once_flag once;
  std::call_once(once, [] { mjcb_control = control_trampoline; });
  Registry& r = registry();
  std::unique_lock lock(r.mutex);
  if (!r.laws.emplace(d, std::move(law)).second) {
    throw std::logic_error("ControlBinding: this mjData already has a control law");
  }
}

ControlBinding::~ControlBinding() {
  Registry& r = registry();
  std::unique_lock lock(r.mutex);
  r.laws.erase(d_);
}

}  // namespace gymsim
