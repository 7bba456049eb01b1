// SPDX-License-Identifier: BSD-3-Clause
// docs/methods.md, "SUNDIALS solver settings", shows the settings tables of the SUNDIALS adapters
// as they are declared (lib/src/sundials/cvode_integrator.cpp, arkode_integrator.cpp: one entry
// per setting, with its key, value and call). Each table in the file must equal the one made
// from the declarations; on a difference the test prints the table to put between the markers.
#define BOOST_TEST_MODULE settings_docs
#include "sundials/detail/settings_table.hpp"

#include <boost/test/unit_test.hpp>

#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace sd = ordo::sundials_detail;

/// docs/methods.md of the source tree (the path comes from CMake).
std::string methods_md() {
  std::ifstream in(ORDO_METHODS_MD);
  BOOST_REQUIRE_MESSAGE(in, "cannot read " << ORDO_METHODS_MD);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The lines between "<!-- begin settings table: name -->" and "<!-- end settings table: name
/// -->", or "<no markers>".
std::string table_in(const std::string& doc, const std::string& name) {
  const std::string begin = "<!-- begin settings table: " + name + " -->\n";
  const std::string end = "<!-- end settings table: " + name + " -->";
  const auto from = doc.find(begin);
  const auto to = doc.find(end);
  if (from == std::string::npos || to == std::string::npos || to < from) return "<no markers>";
  return doc.substr(from + begin.size(), to - from - begin.size());
}

void check_table(const std::string& name, const std::string& declared) {
  const std::string documented = table_in(methods_md(), name);
  BOOST_CHECK_MESSAGE(documented == declared,
                      "docs/methods.md's " << name << " settings table is not the declared one:\n"
                                           << documented << "\nThe declared table is:\n"
                                           << declared);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(settings_docs)

BOOST_AUTO_TEST_CASE(cvode_table_shows_the_declared_settings) {
  check_table("cvode", sd::cvode_settings_markdown());
}

BOOST_AUTO_TEST_CASE(arkode_table_shows_the_declared_settings) {
  check_table("arkode", sd::arkode_settings_markdown());
}

BOOST_AUTO_TEST_SUITE_END()
