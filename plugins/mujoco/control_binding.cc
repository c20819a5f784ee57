#include "plugins/mujoco/control_binding.h"

#include <atomic>
#include <cstdint>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>
#include <unordered_map>

namespace gymsim {
namespace {

// The registry: mjData -> law. Only the owner of an mjData registers and
// unregisters its law, and a law is only called with its own mjData, from the
// thread stepping it. A map element's address survives inserts and erases of
// other elements, so a law found once may be called without the lock until the
// registry changes; `generation` counts the changes.
// `previous` is what mjcb_control was when the trampoline took it (another copy of this code in
// the same process, say libgymsim beside a program's own static gymsim, or a program's callback):
// it answers for the mjData this registry does not know.
struct Registry {
  std::shared_mutex mutex;
  std::unordered_map<const mjData*, ControlCallback> laws;
  std::atomic<std::uint64_t> generation{0};
  mjfGeneric previous = nullptr;
};

Registry& registry() {
  static Registry r;
  return r;
}

// per-thread cache of the last lookup: under RK4 the trampoline runs four times
// a step, and a shared lock on every call makes threads contend for its cache line
struct Cache {
  const mjData* d = nullptr;
  const ControlCallback* law = nullptr;
  std::uint64_t generation = ~std::uint64_t{0};
};
thread_local Cache cache;

// the trampoline: dispatch to the law registered for d; leave ctrl alone otherwise
void control_trampoline(const mjModel* m, mjData* d) {
  Registry& r = registry();
  const std::uint64_t generation = r.generation.load(std::memory_order_acquire);
  if (cache.d != d || cache.generation != generation) {
    std::shared_lock lock(r.mutex);
    auto it = r.laws.find(d);
    cache = {d, it == r.laws.end() ? nullptr : &it->second,
             r.generation.load(std::memory_order_relaxed)};
  }
  if (cache.law) {
    (*cache.law)(d->time, d->qpos, d->qvel, d->ctrl);
  } else if (r.previous) {
    r.previous(m, d);
  }
}

}  // namespace

ControlBinding::ControlBinding(const mjData* d, ControlCallback law) : d_(d) {
  if (!law) throw std::invalid_argument("ControlBinding: empty control law");
  static std::once_flag once;
  std::call_once(once, [] {
    if (mjcb_control != control_trampoline) registry().previous = mjcb_control;
    mjcb_control = control_trampoline;
  });
  Registry& r = registry();
  std::unique_lock lock(r.mutex);
  if (!r.laws.emplace(d, std::move(law)).second) {
    throw std::logic_error("ControlBinding: this mjData already has a control law");
  }
  r.generation.fetch_add(1, std::memory_order_release);
}

ControlBinding::~ControlBinding() {
  Registry& r = registry();
  std::unique_lock lock(r.mutex);
  r.laws.erase(d_);
  r.generation.fetch_add(1, std::memory_order_release);
}

}  // namespace gymsim
