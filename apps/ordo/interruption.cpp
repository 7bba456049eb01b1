// SPDX-License-Identifier: BSD-3-Clause
// Signal handlers, the watchdog that enforces "exit 130 within about a second", and the registry
// of temporary files it removes.
#include "interruption.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "ordo/core/interrupt.hpp"

namespace ordo::cli {
namespace {

/// How long the command gets to unwind on its own before the watchdog ends the process.
constexpr long grace_ms = 1000;

std::atomic<int> first_signal{0};
std::atomic<bool> reported{false};
int wake_fd = -1;  ///< the write end of the watchdog's pipe
pid_t owner = 0;   ///< the tool's pid; a forked child (isolated runs) only sets the flag
char prefix[128];  ///< "ordo <command>: interrupted", built before any signal
std::size_t prefix_length = 0;

// Never destroyed: the watchdog may use them while the process is exiting.
std::mutex& registry_mutex = *new std::mutex;
std::vector<std::string>& registry = *new std::vector<std::string>;

extern "C" void on_signal(int signal) {
  const int saved = errno;
  int expected = 0;
  first_signal.compare_exchange_strong(expected, signal);
  request_interrupt();
  if (wake_fd >= 0 && ::getpid() == owner) {
    const char byte = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd, &byte, 1);
  }
  errno = saved;
}

/// The pids of the tool's own children (plot step, isolated measuring runs), from /proc.
std::vector<pid_t> children() {
  std::vector<pid_t> pids;
  DIR* proc = ::opendir("/proc");
  if (!proc) return pids;
  const pid_t self = ::getpid();
  while (const dirent* entry = ::readdir(proc)) {
    const char* name = entry->d_name;
    if (name[0] < '0' || name[0] > '9') continue;
    char path[300];
    std::snprintf(path, sizeof path, "/proc/%s/stat", name);
    std::FILE* f = std::fopen(path, "r");
    if (!f) continue;
    char text[512] = "";
    const std::size_t n = std::fread(text, 1, sizeof text - 1, f);
    std::fclose(f);
    text[n] = '\0';
    // "pid (comm) state ppid ...": comm may contain spaces and parentheses; read after the last ')'
    const char* close = std::strrchr(text, ')');
    char state = 0;
    int ppid = 0;
    if (close && std::sscanf(close + 1, " %c %d", &state, &ppid) == 2 && ppid == self)
      pids.push_back(static_cast<pid_t>(std::atoi(name)));
  }
  ::closedir(proc);
  return pids;
}

/// The command did not unwind in time: clean up for it and end the process.
[[noreturn]] void force_exit() {
  {
    std::lock_guard lock(registry_mutex);  // no rename can commit a file from now on
    for (const auto& path : registry) {    // a file, or a temporary folder with its files (--vtk)
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
    for (const pid_t pid : children()) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
    report_interrupt();
    std::_Exit(130);
  }
}

void sleep_ms(long ms) {
  timespec t{ms / 1000, (ms % 1000) * 1000000L};
  while (::nanosleep(&t, &t) != 0 && errno == EINTR) {
  }
}

void watchdog(int read_fd) {
  sigset_t blocked;
  sigemptyset(&blocked);
  sigaddset(&blocked, SIGINT);
  sigaddset(&blocked, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &blocked, nullptr);  // the handlers run on the other threads
  char byte = 0;
  while (::read(read_fd, &byte, 1) < 0 && errno == EINTR) {
  }
  sleep_ms(grace_ms);
  force_exit();
}

}  // namespace

void install_interrupt_handlers(const std::string& command) {
  owner = ::getpid();
  const int n = std::snprintf(prefix, sizeof prefix, "ordo %s: interrupted", command.c_str());
  prefix_length = n > 0 ? std::min(static_cast<std::size_t>(n), sizeof prefix - 1) : 0;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return;  // no watchdog; the handlers still work
  wake_fd = fds[1];
  std::thread(watchdog, fds[0]).detach();
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGPIPE, &ignore, nullptr);
}

int interrupt_signal() noexcept { return first_signal.load(); }

void report_interrupt() noexcept {
  if (reported.exchange(true)) return;
  const char* tail = first_signal.load() == SIGTERM ? " (SIGTERM)\n" : " (SIGINT)\n";
  char line[sizeof prefix + 16];
  std::memcpy(line, prefix, prefix_length);
  const std::size_t tail_length = std::strlen(tail);
  std::memcpy(line + prefix_length, tail, tail_length);
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line, prefix_length + tail_length);
}

void register_temporary(const std::string& path) {
  std::lock_guard lock(registry_mutex);
  registry.push_back(path);
}

void unregister_temporary(const std::string& path) noexcept {
  std::lock_guard lock(registry_mutex);
  const auto it = std::find(registry.begin(), registry.end(), path);
  if (it != registry.end()) registry.erase(it);
}

int rename_temporary(const std::string& temporary, const std::string& target) noexcept {
  std::lock_guard lock(registry_mutex);
  const int status = std::rename(temporary.c_str(), target.c_str()) == 0 ? 0 : errno;
  if (status == 0) {
    const auto it = std::find(registry.begin(), registry.end(), temporary);
    if (it != registry.end()) registry.erase(it);
  }
  return status;
}

}  // namespace ordo::cli
