#pragma once
// Path tracing with next-event estimation and MIS (see integrator.h).

#include "render/integrator.h"

#include <memory>

namespace ct {

/// The `path` integrator.
std::unique_ptr<Integrator> makePathIntegrator(const IntegratorContext& context);

}  // namespace ct
