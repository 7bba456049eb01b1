// SPDX-License-Identifier: BSD-3-Clause
// Private: setting_text() now lives in core/format.hpp with the library's other number
// formatting; this header stays for the files that include it by this name (lib/src/sundials/).
#pragma once

#include "core/format.hpp"
