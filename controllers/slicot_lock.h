#pragma once

// SLICOT 5.0 and the reference LAPACK under it make no reentrancy promise (SAVEd locals may be
// shared between routines), so every call into SLICOT from gymsim holds this one lock.

#include <mutex>

namespace gymsim {

std::mutex& slicot_mutex();

}  // namespace gymsim
