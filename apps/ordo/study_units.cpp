// SPDX-License-Identifier: BSD-3-Clause
// Units of work over pinned threads or MPI ranks, and the tool's reference cache.
#include "study_units.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <thread>

#include "cli.hpp"
#include "interruption.hpp"
#include "mpi_ranks.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/interrupt.hpp"
#include "output_files.hpp"
#include "results_json.hpp"

namespace ordo::cli {
namespace {

constexpr int tag_request = 1;  ///< rank r -> 0: "give me a unit" (empty)
constexpr int tag_assign = 2;   ///< 0 -> rank r: the unit's index, or -1: none left
constexpr int tag_line = 3;     ///< rank r -> 0: a unit's or a reference's line

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The cores this process may run on.
std::vector<int> usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cores;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cores;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &set)) cores.push_back(cpu);
  return cores;
}

/// Pins the calling thread to one core.
void pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

/// Unit i run on this thread, as its line.
nlohmann::json unit_line(const StudyUnits& units, std::size_t i,
                         const std::function<void()>& poll) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json data = units.run(i, poll);
  // An interrupt during the unit may have ended some of its runs early (as failures): such a unit
  // is not finished, and is never written.
  ordo::throw_if_interrupted();
  return {{"unit", units.key(i)},
          {"host", mpi::host()},
          {"rank", mpi::rank()},
          {"core", sched_getcpu()},
          {"seconds", seconds_since(start)},
          {"data", std::move(data)}};
}

/// The units on `workers` threads of this process, each pinned to its own core when timed; the
/// calling thread is worker 0 (its affinity restored after). Each line is appended at once.
void run_on_threads(const StudyUnits& units, const std::vector<std::size_t>& todo,
                    std::size_t workers, ResultsFile* file, std::vector<nlohmann::json>& lines) {
  const std::vector<int> cores = usable_cores();
  // Timed units are pinned, one worker per core, also a single worker: no migration mid-run.
  const bool pin = units.timed && cores.size() >= workers;
  cpu_set_t saved;
  CPU_ZERO(&saved);
  if (pin) pthread_getaffinity_np(pthread_self(), sizeof saved, &saved);
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::size_t failed = none;
  std::exception_ptr failure;
  const auto work = [&](std::size_t worker) {
    if (pin) pin_to(cores[worker]);
    while (!stop.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      try {
        nlohmann::json line = unit_line(units, todo[k], [] {});
        if (file) file->append(line);
        lines[todo[k]] = std::move(line);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (k < failed) {
          failed = k;
          failure = std::current_exception();
        }
        stop.store(true);
      }
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work, w);
  work(0);
  for (auto& t : threads) t.join();
  if (pin) pthread_setaffinity_np(pthread_self(), sizeof saved, &saved);
  if (failure) std::rethrow_exception(failure);
}

/// Rank 0 under MPI. A coordinator thread hands out the units one at a time on request and
/// writes every line that comes back; it sleeps 10 ms whenever no message is waiting, so it takes
/// next to nothing from the core that the main thread times its own share of the units on. The main
/// thread makes no MPI call meanwhile (MPI_THREAD_SERIALIZED).
void coordinate_ranks(const StudyUnits& units, const std::vector<std::size_t>& todo,
                      ResultsFile* file, ToolReferenceCache* cache,
                      std::vector<nlohmann::json>& lines) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> local_done{false}, stop{false};
  std::mutex lines_mutex;
  std::exception_ptr coordinator_failure;
  std::map<std::string, std::size_t> index_of;
  for (std::size_t i : todo) index_of[units.key(i)] = i;
  const auto keep = [&](std::size_t i, nlohmann::json line) {
    if (file) file->append(line);
    const std::lock_guard<std::mutex> lock(lines_mutex);
    lines[i] = std::move(line);
  };
  std::thread coordinator([&] {
    int working = mpi::size() - 1;  // ranks not yet told that no unit is left
    std::size_t in_flight = 0;      // units handed out and not yet back
    try {
      while (!stop.load()) {
        bool any = false;
        while (std::optional<mpi::Message> m = mpi::poll()) {
          any = true;
          if (m->tag == tag_request) {
            const std::size_t k = next.fetch_add(1);
            const bool left = k < todo.size();
            mpi::send(m->source, tag_assign, left ? std::to_string(todo[k]) : "-1");
            left ? ++in_flight : --working;
            continue;
          }
          nlohmann::json line = nlohmann::json::parse(m->text);
          if (line.contains("reference")) {
            if (cache) cache->accept_line(line);
            continue;
          }
          const std::size_t i = index_of.at(line["unit"].get<std::string>());
          keep(i, std::move(line));
          --in_flight;
        }
        if (local_done.load() && working == 0 && in_flight == 0) return;
        if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    } catch (...) {
      coordinator_failure = std::current_exception();
      stop.store(true);
    }
  });
  try {
    for (std::size_t k; !stop.load() && (k = next.fetch_add(1)) < todo.size();)
      keep(todo[k], unit_line(units, todo[k], [] {}));
  } catch (...) {
    stop.store(true);
    coordinator.join();
    throw;
  }
  local_done.store(true);
  coordinator.join();
  if (coordinator_failure) std::rethrow_exception(coordinator_failure);
}

/// A rank other than 0: asks rank 0 for a unit, runs it, sends its line, and asks again. No
/// asking ahead: rank 0's coordinator answers within its 10 ms sleep, and a unit reserved ahead
/// would wait at the end while another rank idles.
void work_for_rank_0(const StudyUnits& units) {
  for (;;) {
    mpi::send(0, tag_request, "");
    const mpi::Message m = mpi::wait();
    const long i = std::stol(m.text);
    if (i < 0) return;
    nlohmann::json line = unit_line(units, static_cast<std::size_t>(i), [] { mpi::progress(); });
    mpi::send(0, tag_line, line.dump());
  }
}

/// agree(true) on every rank: throws, quietly on the ranks that passed, when another failed.
void require_every_rank() {
  const std::vector<int> failed = mpi::agree(true);
  if (failed.empty()) return;
  throw InputError("rank " + std::to_string(failed.front()) +
                   " stopped before the study (its message says why)");
}

}  // namespace

void add_results_options(boost::program_options::options_description& options) {
  auto file = [] { return boost::program_options::value<std::string>()->value_name("FILE"); };
  options.add_options()  //
      ("results", file(),
       "write each finished unit of work (grid point, method, reference) to this new JSON-lines "
       "file as it is done (docs/scaling.md)")  //
      ("resume", file(),
       "continue the study of this results file: run only the units it lacks, append them, and "
       "report as an uninterrupted run would")  //
      ("reference-cache", file(),
       "JSON-lines file of computed references, read first and appended to: studies of the same "
       "problem and reference settings share them");
}

ResultsRequest read_results_options(const boost::program_options::variables_map& vm,
                                    OutputPlan& plan) {
  ResultsRequest r;
  r.results = option_value(vm, "results");
  r.resume = option_value(vm, "resume");
  r.reference_cache = option_value(vm, "reference-cache");
  if (r.results && r.resume)
    throw InputError("--resume: not with --results (--resume FILE appends to FILE)");
  if (mpi::rank() != 0) return r;  // rank 0 alone writes (and sees) the files
  if (r.results) {
    if (std::ifstream(*r.results).good())
      throw InputError("--results: '" + *r.results + "' exists (use --resume " + *r.results +
                       " to continue that study, or another name)");
    plan.add_output("--results", *r.results);
  }
  if (r.resume) {
    if (!std::ifstream(*r.resume).good())
      throw InputError("--resume: cannot read '" + *r.resume + "' (start with --results FILE)");
    plan.add_output("--resume", *r.resume);
  }
  if (r.reference_cache) plan.add_output("--reference-cache", *r.reference_cache);
  return r;
}

std::unique_ptr<ResultsFile> open_results(const ResultsRequest& request,
                                          const nlohmann::json& study) {
  require_every_rank();  // before rank 0 creates anything
  if (mpi::rank() != 0) return nullptr;
  if (request.results) return ResultsFile::create(*request.results, study);
  if (request.resume) return ResultsFile::resume(*request.resume, study);
  return nullptr;
}

void check_unit_jobs(int jobs, bool timed) {
  const std::size_t cores = usable_cores().size();
  if (mpi::active() && jobs > 1)
    throw InputError("--jobs " + std::to_string(jobs) +
                     ": one job per rank under mpirun (start more ranks instead)");
  if (timed && static_cast<std::size_t>(jobs) > std::max<std::size_t>(cores, 1))
    throw InputError("--jobs " + std::to_string(jobs) +
                     ": timed runs take a core each, and this process may use " +
                     std::to_string(cores) + " (sched_getaffinity); use --jobs " +
                     std::to_string(cores) + " or fewer");
}

std::vector<nlohmann::json> run_units(const StudyUnits& units, ResultsFile* file, int jobs,
                                      ToolReferenceCache* cache, UnitsTime* time) {
  const auto start = std::chrono::steady_clock::now();
  check_unit_jobs(jobs, units.timed);
  require_every_rank();
  std::vector<nlohmann::json> lines(units.count);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < units.count; ++i) {
    const nlohmann::json* done = file ? file->unit(units.key(i)) : nullptr;
    if (done)
      lines[i] = *done;
    else
      todo.push_back(i);
  }
  if (units.cost) {  // most costly first; stable: equal costs keep the units' order
    std::vector<double> cost(units.count);
    for (std::size_t i : todo) cost[i] = units.cost(i);
    std::stable_sort(todo.begin(), todo.end(),
                     [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  }
  const std::size_t workers = std::max<std::size_t>(
      1, std::min(static_cast<std::size_t>(jobs), std::max<std::size_t>(todo.size(), 1)));
  if (!mpi::active()) {
    run_on_threads(units, todo, workers, file, lines);
  } else {
    try {
      if (mpi::rank() == 0)
        coordinate_ranks(units, todo, file, cache, lines);
      else
        work_for_rank_0(units);
    } catch (...) {  // the other ranks cannot know: end the job with this rank's status
      mpi::speak();
      if (ordo::interrupt_requested()) mpi::abort(exit_interrupted);
      mpi::abort(report_error(units.command));
    }
    mpi::barrier();
    if (mpi::rank() != 0) lines.clear();
  }
  if (time) {
    time->wall_s = seconds_since(start);
    time->workers = mpi::active() ? static_cast<std::size_t>(mpi::size()) : workers;
    time->run = todo.size();
    time->fresh.assign(units.count, false);
    for (std::size_t i : todo) time->fresh[i] = true;
  }
  return lines;
}

// ------------------------------------------------------------------------ ToolReferenceCache

ToolReferenceCache::ToolReferenceCache(std::string source, ResultsFile* file,
                                       const std::optional<std::string>& cache_path)
    : source_(std::move(source)), file_(file) {
  if (file_)
    for (const auto& [key, data] : file_->references()) known_[key] = data;
  if (cache_path) {
    if (std::ifstream(*cache_path).good()) {
      std::size_t whole_bytes = 0;
      const std::vector<nlohmann::json> lines =
          JsonLinesFile::read("--reference-cache", *cache_path, &whole_bytes);
      for (std::size_t i = 0; i < lines.size(); ++i) {
        if (!lines[i].is_object() || !lines[i].contains("reference") || !lines[i].contains("data"))
          throw InputError("--reference-cache: " + *cache_path + ":" + std::to_string(i + 1) +
                           ": not a reference line (is it a reference cache of ordo?)");
        known_.emplace(lines[i]["reference"].get<std::string>(), lines[i]["data"]);
      }
      if (mpi::rank() == 0)
        JsonLinesFile::cut_torn_line("--reference-cache", *cache_path, whole_bytes);
    }
    if (mpi::rank() == 0)
      cache_file_ = std::make_unique<JsonLinesFile>("--reference-cache", *cache_path, false);
  }
}

std::optional<ReferenceSolution> ToolReferenceCache::find(const std::string& key) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = known_.find(source_ + key);
  if (it == known_.end()) return std::nullopt;
  return reference_from_json(it->second, nullptr);
}

void ToolReferenceCache::store(const std::string& key, const ReferenceSolution& reference) {
  const nlohmann::json line = {{"reference", source_ + key}, {"data", to_json_lossless(reference)}};
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++computed_;
    if (!known_.emplace(source_ + key, line["data"]).second) return;
  }
  if (mpi::active() && mpi::rank() != 0)
    mpi::send(0, tag_line, line.dump());
  else
    write_line(line);
}

void ToolReferenceCache::accept_line(const nlohmann::json& line) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!known_.emplace(line["reference"].get<std::string>(), line["data"]).second) return;
  }
  write_line(line);
}

void ToolReferenceCache::write_line(const nlohmann::json& line) {
  if (file_) file_->append(line);
  if (cache_file_) cache_file_->append(line);
}

std::size_t ToolReferenceCache::computed() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return computed_;
}

nlohmann::json time_split_json(const UnitsTime& time, std::size_t units, const StudyTime& parts) {
  const double worker_s = time.wall_s * static_cast<double>(time.workers);
  StudyTime whole = parts;
  whole.wall_s = worker_s;
  return {{"wall_s", time.wall_s},
          {"workers", time.workers},
          {"units_run", time.run},
          {"units_resumed", units - time.run},
          {"reference_s", parts.reference_s},
          {"timed_s", parts.timed_s},
          {"warmup_s", parts.warmup_s},
          {"untimed_runs_s", parts.untimed_runs_s},
          {"planning_s", parts.planning_s},
          {"isolation_s", parts.isolation_s},
          {"other_s", whole.other_s()},
          {"references_cached", parts.references_cached}};
}

std::string time_split_text(const nlohmann::json& split) {
  const double wall = split["wall_s"].get<double>();
  const double worker_s = wall * split["workers"].get<double>();
  std::string text = "wall " + format_number(wall, 3) + " s, " +
                     std::to_string(split["workers"].get<std::size_t>()) + " worker(s), " +
                     std::to_string(split["units_run"].get<std::size_t>()) + " unit(s) run";
  if (split["units_resumed"].get<std::size_t>() > 0)
    text += ", " + std::to_string(split["units_resumed"].get<std::size_t>()) + " resumed";
  text += ":";
  const std::pair<const char*, const char*> parts[] = {
      {"reference_s", "references"}, {"timed_s", "timed runs"},
      {"warmup_s", "warm-ups"},      {"untimed_runs_s", "untimed runs"},
      {"planning_s", "planning"},    {"isolation_s", "isolation"},
      {"other_s", "other"}};
  for (const auto& [key, name] : parts) {
    const double share = worker_s > 0 ? 100 * split[key].get<double>() / worker_s : 0;
    char percent[32];
    std::snprintf(percent, sizeof percent, "%.1f%%", share);
    text += std::string(key == parts[0].first ? " " : ", ") + name + " " + percent;
  }
  if (split["references_cached"].get<int>() > 0)
    text += " (" + std::to_string(split["references_cached"].get<int>()) +
            " reference(s) from the cache)";
  return text;
}

std::string system_source(const std::string& scene_file, const std::string& plugin_file,
                          const std::string& system_name) {
  const std::string& path = scene_file.empty() ? plugin_file : scene_file;
  if (path.empty()) return "";
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a of the file's bytes
  for (char c; in.get(c);) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return (scene_file.empty() ? "plugin:" : "scene:") + std::to_string(h) + ":" + system_name + ";";
}

}  // namespace ordo::cli
