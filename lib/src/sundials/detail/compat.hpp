// SPDX-License-Identifier: BSD-3-Clause
// Everything that differs between SUNDIALS versions, in one place with arkode_calls.hpp (this is
// the only file that tests SUNDIALS_VERSION_MAJOR): CVODE's error-handler hook and flag names,
// ERKStep's FSAL bug, the lists of ARKODE's Butcher tables. arkode_calls.hpp holds every
// ERKStep*/ARKStep* call of the adapters. Written against 6.4.1 (Debian 12). A port to 7.x
// touches these two files only: CVodeSetErrHandlerFn becomes SUNContext_PushErrHandler, the
// calls in arkode_calls.hpp become ARKode*, and 7.x adds Butcher tables to the lists below.
#pragma once

#include <cstdlib>
#include <string>
#include <string_view>

#include <arkode/arkode_butcher.h>
#include <arkode/arkode_butcher_dirk.h>
#include <arkode/arkode_butcher_erk.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sundials/sundials_config.h>

#if SUNDIALS_VERSION_MAJOR != 6 || SUNDIALS_VERSION_MINOR < 4
#error \
    "ordo's SUNDIALS adapters support SUNDIALS 6.4-6.x; port lib/src/sundials/detail/compat.hpp and arkode_calls.hpp"
#endif

namespace ordo::sundials_detail {

/// The signature of SUNDIALS 6's error handlers (CVErrHandlerFn, ARKErrHandlerFn).
using ErrorHandlerFn = void (*)(int error_code, const char* module, const char* function, char* msg,
                                void* user_data);

inline int cvode_set_error_handler(void* mem, ErrorHandlerFn fn, void* data) {
  return CVodeSetErrHandlerFn(mem, fn, data);
}

/// SUNDIALS 6 returns flag names in malloc'd storage that the caller frees.
inline std::string take_flag_name(char* name) {
  std::string s = name != nullptr ? name : "UNKNOWN_FLAG";
  std::free(name);
  return s;
}
inline std::string cvode_flag_name(long flag) {
  return take_flag_name(CVodeGetReturnFlagName(flag));
}
inline std::string cvode_ls_flag_name(long flag) {
  return take_flag_name(CVodeGetLinReturnFlagName(flag));
}

/// @brief ERKStep's first-same-as-last bug (llnl/sundials issue #311, fixed by PR #324, 2023).
/// SUNDIALS 6.4 ERKStep takes the last stage's f as the next step's first whenever c_s = 1,
/// which is right only when the last row of A equals b (a true FSAL table). Tables with c_s = 1
/// that are not FSAL (Heun-Euler, the ARK*_ERK tables, Verner 8(5)6, a custom RK4) then compute
/// a different, lower-order method. The adapter works around it by resetting ERKStep to its own
/// current solution before each step, so the first stage is evaluated afresh (same cost as a
/// correct ERKStep: s evaluations per step). Applied conservatively to every 6.x below 6.7.
inline constexpr bool erkstep_has_fsal_bug =
    SUNDIALS_VERSION_MAJOR == 6 && SUNDIALS_VERSION_MINOR < 7;

/// True when table B is one that ERKStep's FSAL bug miscomputes (c_s = 1, not FSAL). The 1e-10
/// is ERKStep's own test of c_s = 1 (TINY in arkode_impl.h).
inline bool hit_by_erkstep_fsal_bug(const ARKodeButcherTable B) {
  if (!erkstep_has_fsal_bug || B == nullptr || B->stages < 1) return false;
  const int last = B->stages - 1;
  if (!(B->c[last] - 1.0 <= 1e-10 && 1.0 - B->c[last] <= 1e-10)) return false;
  for (int j = 0; j < B->stages; ++j) {
    if (B->A[last][j] != B->b[j]) return true;
  }
  return false;
}

/// A built-in Butcher table: its name (as ARKodeButcherTable_Load*ByName spells it) and id.
template <class Id>
struct TableEntry {
  std::string_view name;
  Id id;
};

/// ARKODE 6.4's explicit tables (arkode_butcher_erk.h). Looked up by ordo itself, because
/// ARKodeButcherTable_LoadERKByName prints to stderr on an unknown name.
inline constexpr TableEntry<ARKODE_ERKTableID> erk_tables[] = {
    {"ARKODE_HEUN_EULER_2_1_2", ARKODE_HEUN_EULER_2_1_2},
    {"ARKODE_BOGACKI_SHAMPINE_4_2_3", ARKODE_BOGACKI_SHAMPINE_4_2_3},
    {"ARKODE_ARK324L2SA_ERK_4_2_3", ARKODE_ARK324L2SA_ERK_4_2_3},
    {"ARKODE_ZONNEVELD_5_3_4", ARKODE_ZONNEVELD_5_3_4},
    {"ARKODE_ARK436L2SA_ERK_6_3_4", ARKODE_ARK436L2SA_ERK_6_3_4},
    {"ARKODE_SAYFY_ABURUB_6_3_4", ARKODE_SAYFY_ABURUB_6_3_4},
    {"ARKODE_CASH_KARP_6_4_5", ARKODE_CASH_KARP_6_4_5},
    {"ARKODE_FEHLBERG_6_4_5", ARKODE_FEHLBERG_6_4_5},
    {"ARKODE_DORMAND_PRINCE_7_4_5", ARKODE_DORMAND_PRINCE_7_4_5},
    {"ARKODE_ARK548L2SA_ERK_8_4_5", ARKODE_ARK548L2SA_ERK_8_4_5},
    {"ARKODE_VERNER_8_5_6", ARKODE_VERNER_8_5_6},
    {"ARKODE_FEHLBERG_13_7_8", ARKODE_FEHLBERG_13_7_8},
    {"ARKODE_KNOTH_WOLKE_3_3", ARKODE_KNOTH_WOLKE_3_3},
    {"ARKODE_ARK437L2SA_ERK_7_3_4", ARKODE_ARK437L2SA_ERK_7_3_4},
    {"ARKODE_ARK548L2SAb_ERK_8_4_5", ARKODE_ARK548L2SAb_ERK_8_4_5},
};

/// ARKODE 6.4's diagonally implicit tables (arkode_butcher_dirk.h).
inline constexpr TableEntry<ARKODE_DIRKTableID> dirk_tables[] = {
    {"ARKODE_SDIRK_2_1_2", ARKODE_SDIRK_2_1_2},
    {"ARKODE_BILLINGTON_3_3_2", ARKODE_BILLINGTON_3_3_2},
    {"ARKODE_TRBDF2_3_3_2", ARKODE_TRBDF2_3_3_2},
    {"ARKODE_KVAERNO_4_2_3", ARKODE_KVAERNO_4_2_3},
    {"ARKODE_ARK324L2SA_DIRK_4_2_3", ARKODE_ARK324L2SA_DIRK_4_2_3},
    {"ARKODE_CASH_5_2_4", ARKODE_CASH_5_2_4},
    {"ARKODE_CASH_5_3_4", ARKODE_CASH_5_3_4},
    {"ARKODE_SDIRK_5_3_4", ARKODE_SDIRK_5_3_4},
    {"ARKODE_KVAERNO_5_3_4", ARKODE_KVAERNO_5_3_4},
    {"ARKODE_ARK436L2SA_DIRK_6_3_4", ARKODE_ARK436L2SA_DIRK_6_3_4},
    {"ARKODE_KVAERNO_7_4_5", ARKODE_KVAERNO_7_4_5},
    {"ARKODE_ARK548L2SA_DIRK_8_4_5", ARKODE_ARK548L2SA_DIRK_8_4_5},
    {"ARKODE_ARK437L2SA_DIRK_7_3_4", ARKODE_ARK437L2SA_DIRK_7_3_4},
    {"ARKODE_ARK548L2SAb_DIRK_8_4_5", ARKODE_ARK548L2SAb_DIRK_8_4_5},
    {"ARKODE_ESDIRK324L2SA_4_2_3", ARKODE_ESDIRK324L2SA_4_2_3},
    {"ARKODE_ESDIRK325L2SA_5_2_3", ARKODE_ESDIRK325L2SA_5_2_3},
    {"ARKODE_ESDIRK32I5L2SA_5_2_3", ARKODE_ESDIRK32I5L2SA_5_2_3},
    {"ARKODE_ESDIRK436L2SA_6_3_4", ARKODE_ESDIRK436L2SA_6_3_4},
    {"ARKODE_ESDIRK43I6L2SA_6_3_4", ARKODE_ESDIRK43I6L2SA_6_3_4},
    {"ARKODE_QESDIRK436L2SA_6_3_4", ARKODE_QESDIRK436L2SA_6_3_4},
    {"ARKODE_ESDIRK437L2SA_7_3_4", ARKODE_ESDIRK437L2SA_7_3_4},
    {"ARKODE_ESDIRK547L2SA_7_4_5", ARKODE_ESDIRK547L2SA_7_4_5},
    {"ARKODE_ESDIRK547L2SA2_7_4_5", ARKODE_ESDIRK547L2SA2_7_4_5},
};

}  // namespace ordo::sundials_detail
