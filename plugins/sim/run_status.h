// How a simulated run ended.
#pragma once

namespace gymsim {

enum class RunStatus {
  ok,        // ran to the end
  diverged,  // the state became non-finite or too large (the message says when)
  stopped,   // the law asked to stop (a singular point, say; the message says why)
  escaped,   // step_norm stayed at or above the run's escape_norm (ClosedLoopSettings)
};
const char* to_string(RunStatus status);

}  // namespace gymsim
