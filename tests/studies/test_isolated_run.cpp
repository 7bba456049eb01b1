// SPDX-License-Identifier: BSD-3-Clause
// Isolated runs (a private part of the library, lib/src/studies/isolated_run.hpp): the payload
// comes back field by field, an error thrown in the child is raised in the parent as the same
// type with its message, and a child that dies costs a failed run, not the caller.
#define BOOST_TEST_MODULE isolated_run
#include "studies/isolated_run.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <csignal>
#include <limits>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <vector>

#include "ordo/core/errors.hpp"

using ordo::detail::MessageReader;
using ordo::detail::MessageWriter;
using ordo::detail::run_isolated;

namespace {

/// The exact type and what() of the exception run_isolated() raises for work.
std::pair<std::type_index, std::string> raised(const std::function<void(MessageWriter&)>& work) {
  try {
    run_isolated(work);
  } catch (const std::exception& e) {
    return {typeid(e), e.what()};
  }
  BOOST_FAIL("no error");
  return {typeid(void), ""};
}

}  // namespace

BOOST_AUTO_TEST_SUITE(isolated_run)

BOOST_AUTO_TEST_CASE(the_payload_comes_back_field_by_field_with_the_peak_memory) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  ordo::detail::IsolatedRun run = run_isolated([&](MessageWriter& out) {
    out.put(std::int64_t{-42});
    out.put(std::string("with\0nul", 8));
    out.put(std::vector<double>{0.1, -0.0, tiny});
    out.put(1.0 / 3.0);
  });
  BOOST_TEST_REQUIRE(run.reported);
  BOOST_TEST(run.failure.empty());
  BOOST_TEST(run.peak_rss_kb > 0);
  BOOST_TEST(run.result.get_int() == -42);
  BOOST_TEST(run.result.get_string() == std::string("with\0nul", 8));
  const std::vector<double> values = run.result.get_doubles();
  BOOST_TEST_REQUIRE(values.size() == 3u);
  BOOST_TEST(values[0] == 0.1);
  BOOST_TEST(std::signbit(values[1]));
  BOOST_TEST(values[2] == tiny);
  BOOST_TEST(run.result.get_double() == 1.0 / 3.0);  // bit for bit
  BOOST_TEST(run.result.at_end());
  BOOST_CHECK_THROW(run.result.get_int(), std::runtime_error);  // past the end
}

BOOST_AUTO_TEST_CASE(errors_in_the_child_are_raised_as_the_same_type) {
  try {
    run_isolated([](MessageWriter&) { throw ordo::OptionError("reference.rtol", "must be > 0"); });
    BOOST_FAIL("no error");
  } catch (const ordo::OptionError& e) {
    BOOST_TEST(e.field() == "reference.rtol");
    BOOST_TEST(e.message() == "must be > 0");
  }
  using Raised = std::pair<std::type_index, std::string>;
  BOOST_TEST((raised([](MessageWriter&) { throw ordo::InputError("scene.toml:3:1: bad"); }) ==
              Raised{typeid(ordo::InputError), "scene.toml:3:1: bad"}));
  BOOST_TEST((raised([](MessageWriter&) { throw ordo::SolverError("rk4: budget exhausted"); }) ==
              Raised{typeid(ordo::SolverError), "rk4: budget exhausted"}));
  BOOST_TEST((raised([](MessageWriter&) { throw std::logic_error("other"); }) ==
              Raised{typeid(std::runtime_error), "other"}));
}

BOOST_AUTO_TEST_CASE(a_child_that_dies_is_a_failed_run_with_its_signal) {
  const ordo::detail::IsolatedRun run = run_isolated([](MessageWriter& out) {
    out.put(std::int64_t{1});
    std::raise(SIGKILL);
  });
  BOOST_TEST(!run.reported);
  BOOST_TEST(run.failure == "the measuring process died (signal " + std::to_string(SIGKILL) + ")");
}

BOOST_AUTO_TEST_CASE(a_truncated_message_is_rejected) {
  MessageWriter w;
  w.put(std::string_view("abc"));
  std::string bytes = w.bytes();
  bytes.pop_back();
  MessageReader r(bytes);
  BOOST_CHECK_THROW(r.get_string(), std::runtime_error);
  BOOST_CHECK_THROW(ordo::detail::ChildMessage::decode(bytes), std::runtime_error);
}

BOOST_AUTO_TEST_SUITE_END()
