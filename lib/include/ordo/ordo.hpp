// SPDX-License-Identifier: BSD-3-Clause
// Umbrella header: everything a research code needs to integrate its own system with any of
// ordo's methods, and the built-in problems and scenes.
#pragma once

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/ode_system.hpp"
#include "ordo/core/stats.hpp"
#include "ordo/core/types.hpp"
#include "ordo/integrate/integrator.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
