// SPDX-License-Identifier: BSD-3-Clause
// How the tableau files build their tableaux (butcher_tableau.cpp, embedded_tableaux.cpp):
// A given row by row, c computed as the row sums.
#pragma once

#include <initializer_list>
#include <string>

#include "ordo/steppers/butcher_tableau.hpp"

namespace ordo::detail {

/// @brief An explicit or diagonally implicit tableau from A (s x s, row-major) and b; c_i is
/// the row sum of A.
ButcherTableau make_tableau(std::string name, int order, std::initializer_list<double> a,
                            std::initializer_list<double> b);

/// @brief An explicit tableau from the rows of A below the diagonal (row i has i entries, the
/// first row none), b, the embedded weights (empty: no embedding) and c (empty: the row sums of
/// A; the published c where the row sums cancel, so that c keeps its exact decimals).
ButcherTableau make_explicit(std::string name, int order,
                             std::initializer_list<std::initializer_list<double>> lower_rows,
                             std::initializer_list<double> b, int embedded_order = 0,
                             std::initializer_list<double> b_embedded = {},
                             std::initializer_list<double> c = {});

}  // namespace ordo::detail
