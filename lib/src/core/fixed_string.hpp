// SPDX-License-Identifier: BSD-3-Clause
// Private: a string literal as a template argument (a registry id in the method table, a value
// or a function name in the SUNDIALS settings tables).
#pragma once

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace ordo::detail {

template <std::size_t N>
struct FixedString {
  char chars[N]{};
  // NOLINTNEXTLINE(google-explicit-constructor): converts string literals in template arguments
  constexpr FixedString(const char (&s)[N]) { std::copy_n(s, N, chars); }
  constexpr std::string_view view() const { return {chars, N - 1}; }
  constexpr const char* c_str() const { return chars; }
};

}  // namespace ordo::detail
