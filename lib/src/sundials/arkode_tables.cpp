// SPDX-License-Identifier: BSD-3-Clause
// ARKODE's Butcher tables converted to ordo's ButcherTableau (arkode_tables.hpp).
#include "ordo/sundials/arkode_tables.hpp"

#include <algorithm>
#include <memory>
#include <type_traits>

#include <arkode/arkode_butcher.h>
#include <arkode/arkode_butcher_dirk.h>
#include <arkode/arkode_butcher_erk.h>

#include "ordo/core/errors.hpp"
#include "sundials/detail/compat.hpp"

namespace ordo {
namespace sd = sundials_detail;

namespace {

struct TableDeleter {
  void operator()(ARKodeButcherTable table) const noexcept { ARKodeButcherTable_Free(table); }
};
using TablePtr = std::unique_ptr<std::remove_pointer_t<ARKodeButcherTable>, TableDeleter>;

ButcherTableau convert(const ARKodeButcherTableMem& B, std::string_view name, bool dirk) {
  const int s = B.stages;
  ButcherTableau t;
  t.name = std::string(name);
  t.order = B.q;
  t.diagonally_implicit = dirk;
  t.A.resize(s, s);
  t.b.resize(s);
  t.c.resize(s);
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) t.A(i, j) = B.A[i][j];
    t.b(i) = B.b[i];
    t.c(i) = B.c[i];
  }
  if (B.d != nullptr && B.p > 0) {
    t.embedded_order = B.p;
    t.b_embedded = Eigen::Map<const Vector>(B.d, s);
  }
  return t;
}

template <class Entries>
std::optional<ButcherTableau> find_in(const Entries& entries, std::string_view name, bool dirk) {
  for (const auto& entry : entries) {
    if (entry.name != name) continue;
    const TablePtr table(
        dirk ? ARKodeButcherTable_LoadDIRK(static_cast<ARKODE_DIRKTableID>(entry.id))
             : ARKodeButcherTable_LoadERK(static_cast<ARKODE_ERKTableID>(entry.id)));
    if (!table) return std::nullopt;
    return convert(*table, name, dirk);
  }
  return std::nullopt;
}

bool is_kind(const ButcherTableau& t, TableKind kind) {
  switch (kind) {
    case TableKind::explicit_table:
      return !t.diagonally_implicit;
    case TableKind::embedded_explicit_table:
      return !t.diagonally_implicit && t.has_embedding();
    case TableKind::dirk_table:
      return t.diagonally_implicit;
  }
  return false;
}

}  // namespace

std::optional<ButcherTableau> arkode_tableau(std::string_view name) {
  if (auto t = find_in(sd::erk_tables, name, false)) return t;
  return find_in(sd::dirk_tables, name, true);
}

std::vector<std::string> table_names(TableKind kind) {
  std::vector<std::string> names;
  for (const auto& list : {tableaux(), embedded_tableaux(), dirk_tableaux()})
    for (const ButcherTableau* t : list)
      if (is_kind(*t, kind)) names.push_back(t->name);
  const auto add = [&](const auto& entries) {
    for (const auto& entry : entries)
      if (const auto t = arkode_tableau(entry.name); t && is_kind(*t, kind))
        names.emplace_back(entry.name);
  };
  add(sd::erk_tables);
  add(sd::dirk_tables);
  return names;
}

ButcherTableau named_tableau(std::string_view name, TableKind kind, std::string_view method) {
  std::optional<ButcherTableau> t;
  if (const ButcherTableau* own = find_tableau(name)) t = *own;
  if (!t) t = arkode_tableau(name);
  if (t && is_kind(*t, kind)) return *t;
  std::string valid;
  for (const auto& n : table_names(kind)) valid += (valid.empty() ? "" : ", ") + n;
  const char* what = kind == TableKind::dirk_table       ? "diagonally implicit"
                     : kind == TableKind::explicit_table ? "explicit"
                                                         : "explicit embedded";
  // Appended, not "'" + ... + "'": GCC 12 warns falsely (-Wrestrict) on that concatenation.
  std::string quoted(1, '\'');
  quoted.append(name).push_back('\'');
  throw OptionError("table", (t ? quoted + " is not one of the " + std::string(what) + " tables"
                                : "unknown table " + quoted) +
                                 " for " + std::string(method) + " (valid: " + valid + ")");
}

}  // namespace ordo
