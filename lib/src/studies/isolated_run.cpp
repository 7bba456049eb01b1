// SPDX-License-Identifier: BSD-3-Clause
// Private: the fork, the pipe and the wait of an isolated run, the child's peak memory, and the
// explicit encoding of its one message.
#include "studies/isolated_run.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "ordo/core/errors.hpp"

namespace ordo::detail {
namespace {

/// A value of /proc/self/status in kB ("VmHWM:"), -1 when absent.
long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0) return std::strtol(line.c_str() + n, nullptr, 10);
  return -1;
}

/// Resets the process's peak resident set (VmHWM) to its current one (Linux >= 4.0).
bool reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5" << std::flush;
  return static_cast<bool>(f);
}

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

/// Everything the pipe carries until the writer closes it.
std::string read_to_end(int fd) {
  std::string bytes;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) return bytes;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
}

/// The work's message, its exception caught and named by kind.
ChildMessage run_work(const std::function<void(MessageWriter&)>& work) {
  ChildMessage m;
  try {
    MessageWriter out;
    work(out);
    m.payload = out.bytes();
  } catch (const OptionError& e) {
    m.kind = ChildMessage::Kind::option_error;
    m.field = e.field();
    m.payload = e.message();
  } catch (const InputError& e) {
    m.kind = ChildMessage::Kind::input_error;
    m.payload = e.what();
  } catch (const SolverError& e) {
    m.kind = ChildMessage::Kind::solver_error;
    m.payload = e.what();
  } catch (const std::exception& e) {
    m.kind = ChildMessage::Kind::other_error;
    m.payload = e.what();
  } catch (...) {
    m.kind = ChildMessage::Kind::other_error;
    m.payload = "unknown error";
  }
  return m;
}

/// The child's side: never returns.
/// Closes every descriptor the child inherited but the standard ones and its own pipe end: the
/// pipe of another thread's isolated run (studies run them concurrently, `ordo bench --jobs`),
/// inherited at this fork, would keep that thread's reader from its end of file until this child
/// exits.
void close_inherited(int keep) {
  const auto close_from_to = [](unsigned lo, unsigned hi) {
    if (lo > hi) return;
    if (::close_range(lo, hi, 0) == 0) return;
    const long most = std::min<long>(::sysconf(_SC_OPEN_MAX), 65536);
    for (long fd = lo; fd <= std::min<long>(hi, most); ++fd) ::close(static_cast<int>(fd));
  };
  close_from_to(3, static_cast<unsigned>(keep) - 1);
  close_from_to(static_cast<unsigned>(keep) + 1, ~0U);
}

[[noreturn]] void child(int fd, const std::function<void(MessageWriter&)>& work) {
  close_inherited(fd);
  const bool reset = reset_peak_rss();
  ChildMessage m = run_work(work);
  m.peak_reset = reset;
  m.peak_rss_kb = reset ? status_kb("VmHWM:") : -1;
  if (m.peak_rss_kb < 0) {
    m.peak_reset = false;
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    m.peak_rss_kb = u.ru_maxrss;
  }
  const std::string bytes = m.encode();
  const bool sent = write_all(fd, bytes.data(), bytes.size());
  ::close(fd);
  ::_exit(sent ? 0 : 1);
}

/// The error the child reported, as the type it was thrown with.
[[noreturn]] void rethrow(const ChildMessage& m) {
  switch (m.kind) {
    case ChildMessage::Kind::option_error:
      throw OptionError(m.field, m.payload);
    case ChildMessage::Kind::input_error:
      throw InputError(m.payload);
    case ChildMessage::Kind::solver_error:
      throw SolverError(m.payload);
    default:
      throw std::runtime_error(m.payload);
  }
}

}  // namespace

void MessageWriter::put(std::int64_t value) {
  bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
}

void MessageWriter::put(double value) {
  bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
}

void MessageWriter::put(std::string_view text) {
  put(static_cast<std::int64_t>(text.size()));
  bytes_.append(text);
}

void MessageWriter::put(const std::vector<double>& values) {
  put(static_cast<std::int64_t>(values.size()));
  for (double v : values) put(v);
}

void MessageReader::take(void* out, std::size_t size) {
  if (bytes_.size() - at_ < size) throw std::runtime_error("isolated run: a truncated message");
  std::memcpy(out, bytes_.data() + at_, size);
  at_ += size;
}

std::int64_t MessageReader::get_int() {
  std::int64_t value = 0;
  take(&value, sizeof value);
  return value;
}

double MessageReader::get_double() {
  double value = 0;
  take(&value, sizeof value);
  return value;
}

std::string MessageReader::get_string() {
  const std::int64_t n = get_int();
  if (n < 0 || static_cast<std::size_t>(n) > bytes_.size() - at_)
    throw std::runtime_error("isolated run: a truncated message");
  std::string text(static_cast<std::size_t>(n), '\0');
  take(text.data(), text.size());
  return text;
}

std::vector<double> MessageReader::get_doubles() {
  const std::int64_t n = get_int();
  if (n < 0 || static_cast<std::size_t>(n) > (bytes_.size() - at_) / sizeof(double))
    throw std::runtime_error("isolated run: a truncated message");
  std::vector<double> values(static_cast<std::size_t>(n));
  for (double& v : values) v = get_double();
  return values;
}

std::string ChildMessage::encode() const {
  MessageWriter w;
  w.put(static_cast<std::int64_t>(kind));
  w.put(peak_rss_kb);
  w.put(static_cast<std::int64_t>(peak_reset));
  w.put(field);
  w.put(payload);
  return w.bytes();
}

ChildMessage ChildMessage::decode(std::string bytes) {
  MessageReader r(std::move(bytes));
  ChildMessage m;
  const std::int64_t kind = r.get_int();
  if (kind < 0 || kind > static_cast<std::int64_t>(Kind::other_error))
    throw std::runtime_error("isolated run: an unknown message kind");
  m.kind = static_cast<Kind>(kind);
  m.peak_rss_kb = r.get_int();
  m.peak_reset = r.get_int() != 0;
  m.field = r.get_string();
  m.payload = r.get_string();
  if (!r.at_end()) throw std::runtime_error("isolated run: bytes after the message");
  return m;
}

IsolatedRun run_isolated(const std::function<void(MessageWriter&)>& work) {
  int fds[2];
  if (::pipe(fds) != 0) throw SolverError("isolated run: pipe() failed");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw SolverError("isolated run: fork() failed");
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], work);
  }
  ::close(fds[1]);
  std::string bytes = read_to_end(fds[0]);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);

  IsolatedRun run;
  ChildMessage m;
  bool whole = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (whole) {
    try {
      m = ChildMessage::decode(std::move(bytes));
    } catch (const std::runtime_error&) {
      whole = false;
    }
  }
  if (!whole) {
    run.failure = WIFSIGNALED(status) ? "the measuring process died (signal " +
                                            std::to_string(WTERMSIG(status)) + ")"
                                      : "the measuring process failed to report";
    return run;
  }
  if (m.kind != ChildMessage::Kind::result) rethrow(m);
  run.reported = true;
  run.peak_rss_kb = m.peak_rss_kb;
  run.peak_reset = m.peak_reset;
  run.result = MessageReader(std::move(m.payload));
  return run;
}

}  // namespace ordo::detail
