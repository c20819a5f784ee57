// The exit statuses of gymsim, in one place.
#pragma once

namespace gymsim {

enum ExitStatus : int {
  kExitOk = 0,
  kExitError = 1,     // bad input or a failed job (one line on stderr says which)
  kExitUsage = 2,     // a command line that does not parse
  kExitRunNotOk = 3,  // the run diverged or its law stopped it (the summary says why)
};

}  // namespace gymsim
