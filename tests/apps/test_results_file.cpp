// SPDX-License-Identifier: BSD-3-Clause
// Results files (results_file.hpp, docs/scaling.md): the study's identity ignores the order of
// the options and the run-only ones; a new file is refused over an existing one; --resume reads
// the finished lines, refuses another study naming the option that differs, and cuts a torn last
// line off a results file only (never off a file of someone else's); a line is one whole write.
#define BOOST_TEST_MODULE results_file
#include "results_file.hpp"

#include <boost/test/unit_test.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"

using namespace ordo::cli;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// A scratch folder, removed with everything in it.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("ordo-results-" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const json study = study_identity("bench", {"--problem", "membrane", "--methods", "rk4,verlet",
                                            "--jobs", "2", "--sweep", "k=1:4:2"});

json unit(const std::string& key, int value) {
  return {{"unit", key}, {"host", "h"},    {"rank", 0},
          {"core", 0},   {"seconds", 1.5}, {"data", {{"value", value}}}};
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_identity_is_the_sorted_options_that_decide_the_numbers) {
  const json reordered = study_identity(
      "bench", {"--sweep", "k=1:4:2", "--methods", "rk4,verlet", "--problem", "membrane",
                "--format", "json", "--results", "x.jsonl", "--plot", "p.png"});
  BOOST_TEST(reordered == study);
  BOOST_TEST(study_identity("bench", {"--problem", "membrane", "--methods", "rk4"}) != study);
  BOOST_TEST(study_identity("stability", {"--problem", "membrane", "--methods", "rk4,verlet",
                                          "--sweep", "k=1:4:2"}) != study);
  // Repeated flags stay (two sweeps are two options); "--flag=value" counts as its flag.
  const json two = study_identity("bench", {"--sweep", "k=1:4:2", "--sweep=c=1:2:2"});
  BOOST_TEST(two["options"].size() == 2u);
  BOOST_TEST(study_identity("bench", {"--jobs=4", "--sweep", "k=1:4:2"})["options"].size() == 1u);
}

BOOST_AUTO_TEST_CASE(create_refuses_an_existing_file_and_writes_its_header_at_once) {
  const Scratch s;
  const std::string path = s.file("r.jsonl");
  { const auto file = ResultsFile::create(path, study); }
  const std::string header = text_of(path);
  BOOST_TEST(header.find("\"ordo_results\":1") != std::string::npos);
  BOOST_TEST(std::count(header.begin(), header.end(), '\n') == 1);
  BOOST_CHECK_THROW(ResultsFile::create(path, study), ordo::InputError);
  BOOST_TEST(text_of(path) == header);  // untouched
}

BOOST_AUTO_TEST_CASE(resume_reads_the_finished_units_and_appends_whole_lines) {
  const Scratch s;
  const std::string path = s.file("r.jsonl");
  {
    const auto file = ResultsFile::create(path, study);
    file->append(unit("point k=1", 1));
    file->append({{"reference", "key"}, {"data", {{"kind", "precise"}}}});
  }
  const auto resumed = ResultsFile::resume(path, study);
  BOOST_TEST(resumed->resumed_units() == 1u);
  BOOST_TEST_REQUIRE(resumed->unit("point k=1") != nullptr);
  BOOST_TEST((*resumed->unit("point k=1"))["data"]["value"] == 1);
  BOOST_TEST(resumed->unit("point k=4") == nullptr);
  BOOST_TEST(resumed->references().count("key") == 1u);
  resumed->append(unit("point k=4", 4));
  const auto again = ResultsFile::resume(path, study);
  BOOST_TEST(again->resumed_units() == 2u);
}

BOOST_AUTO_TEST_CASE(resume_refuses_another_study_naming_the_option) {
  const Scratch s;
  const std::string path = s.file("r.jsonl");
  { const auto file = ResultsFile::create(path, study); }
  const json other =
      study_identity("bench", {"--problem", "membrane", "--methods", "rk4", "--sweep", "k=1:4:2"});
  try {
    ResultsFile::resume(path, other);
    BOOST_FAIL("another study was resumed");
  } catch (const ordo::InputError& e) {
    BOOST_TEST(std::string(e.what()).find("'--methods rk4") != std::string::npos, e.what());
  }
}

BOOST_AUTO_TEST_CASE(a_torn_last_line_is_cut_off_a_results_file_only) {
  const Scratch s;
  const std::string path = s.file("r.jsonl");
  {
    const auto file = ResultsFile::create(path, study);
    file->append(unit("point k=1", 1));
  }
  const std::string whole = text_of(path);
  {
    std::ofstream torn(path, std::ios::app);
    torn << "{\"unit\":\"point k=4\",\"da";  // a kill in the middle of a write
  }
  const auto resumed = ResultsFile::resume(path, study);
  BOOST_TEST(resumed->resumed_units() == 1u);
  BOOST_TEST(text_of(path) == whole);  // cut back to the whole lines

  // A file that is not a results file is refused and left exactly as it was.
  const std::string foreign = s.file("notes.txt");
  { std::ofstream(foreign) << "{\"a\": 1}\n{\"b\": 2"; }
  const std::string before = text_of(foreign);
  BOOST_CHECK_THROW(ResultsFile::resume(foreign, study), ordo::InputError);
  BOOST_TEST(text_of(foreign) == before);
  // A line that is not JSON names the file and line.
  { std::ofstream(path, std::ios::app) << "not json\n"; }
  try {
    ResultsFile::resume(path, study);
    BOOST_FAIL("a bad line was read");
  } catch (const ordo::InputError& e) {
    BOOST_TEST(std::string(e.what()).find("r.jsonl:3: not a JSON line") != std::string::npos,
               e.what());
  }
}
