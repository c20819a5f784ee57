// Internals of composite control that tests reach into; not part of the library's interface.
#pragma once

#include <Eigen/Core>
#include <functional>

#include "controllers/composite_law.h"
#include "plugins/control/composite/composite_coordinates.h"
#include "plugins/control/composite/composite_design.h"

namespace gymsim::internal {

// composite_closed_loop_jacobian with the law's inputs changed by `xi_map` before the law sees
// them at every evaluation (tests try the paper's printed signs of ξ1 with it).
Eigen::MatrixXd composite_closed_loop_jacobian(CompositeCoordinates& coords,
                                               const CompositeParams& params,
                                               const CompositeTarget& target,
                                               const std::function<void(CompositeInputs&)>& xi_map);

}  // namespace gymsim::internal
