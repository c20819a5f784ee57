#include "controllers/slicot_lock.h"

namespace gymsim {

std::mutex& slicot_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace gymsim
