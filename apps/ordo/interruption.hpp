// SPDX-License-Identifier: BSD-3-Clause
// SIGINT and SIGTERM in the `ordo` tool: the handlers ask the library to stop
// (ordo::request_interrupt), the command unwinds with ordo::Interrupted and exits 130. A watchdog
// thread is the backstop: if the command has not ended one second after the first signal (a long
// call that never checks), it removes the registered temporary files, kills the tool's child
// processes and exits 130 itself. Temporary output files are registered here for that purpose.
#pragma once

#include <string>

namespace ordo::cli {

/// @brief Installs the SIGINT/SIGTERM handlers and starts the watchdog. Call once, from main,
/// before any other thread exists. command names the messages ("ordo <command>: interrupted").
/// SIGPIPE is ignored from then on (a plotting child that dies must not kill the tool).
void install_interrupt_handlers(const std::string& command);

/// The signal received first (SIGINT or SIGTERM), or 0.
int interrupt_signal() noexcept;

/// @brief Prints "ordo <command>: interrupted (SIGINT)" once per process, whoever calls it
/// first (the command unwinding or the watchdog).
void report_interrupt() noexcept;

/// @brief Registers a temporary file, or a temporary folder (removed with its contents), for
/// removal by the watchdog.
void register_temporary(const std::string& path);
/// @brief Forgets a temporary file (removed or renamed by its owner).
void unregister_temporary(const std::string& path) noexcept;
/// @brief Renames a registered temporary to target and forgets it, under the registry's lock (the
/// watchdog removes a file before it is renamed or not at all). @return 0, or the errno.
int rename_temporary(const std::string& temporary, const std::string& target) noexcept;

}  // namespace ordo::cli
