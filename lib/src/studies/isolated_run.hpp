// SPDX-License-Identifier: BSD-3-Clause
// Private: a piece of work run in a forked child process, so that its peak memory is its own and
// a crash costs that piece only. The child reports through a pipe in one typed message -- what it
// is (the work's result or the error it threw), the child's peak resident set, the payload --
// with every field written explicitly (MessageWriter / MessageReader), no struct copied as bytes.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ordo::detail {

/// @brief A message's fields, written one after the other: 8-byte integers and doubles in the
/// machine's byte order (parent and child are the same program), text and arrays after their
/// length.
class MessageWriter {
 public:
  void put(std::int64_t value);
  void put(double value);
  void put(std::string_view text);
  void put(const std::vector<double>& values);
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// @brief Reads the fields of a MessageWriter's bytes back, in the order they were written.
/// @throws std::runtime_error when the bytes end before the field does.
class MessageReader {
 public:
  MessageReader() = default;
  explicit MessageReader(std::string bytes) : bytes_(std::move(bytes)) {}
  std::int64_t get_int();
  double get_double();
  std::string get_string();
  std::vector<double> get_doubles();
  bool at_end() const { return at_ == bytes_.size(); }

 private:
  void take(void* out, std::size_t size);
  std::string bytes_;
  std::size_t at_ = 0;
};

/// @brief What the child reports: its kind, its peak memory and the payload.
struct ChildMessage {
  enum class Kind : std::int64_t {
    result,        ///< payload: the bytes the work wrote
    input_error,   ///< payload: InputError::what()
    option_error,  ///< field and payload: OptionError::field() and message()
    solver_error,  ///< payload: SolverError::what()
    other_error    ///< payload: what() of another exception
  };
  Kind kind = Kind::result;
  std::int64_t peak_rss_kb = -1;  ///< VmHWM, or ru_maxrss when VmHWM could not be reset
  bool peak_reset = false;        ///< VmHWM was reset when the child started
  std::string field;
  std::string payload;

  std::string encode() const;
  /// @throws std::runtime_error for bytes that are not one whole message.
  static ChildMessage decode(std::string bytes);
};

/// @brief The outcome of run_isolated() when the child reported a result.
struct IsolatedRun {
  bool reported = false;  ///< false: the child died or did not report; failure says which
  std::string failure;
  std::int64_t peak_rss_kb = -1;  ///< the child's peak resident set, kB
  /// VmHWM was reset (clear_refs 5) when the child started: peak_rss_kb is the resident baseline
  /// inherited at the fork plus the work's own peak. Otherwise it is ru_maxrss, which includes
  /// the parent's resident set at the fork.
  bool peak_reset = false;
  MessageReader result;  ///< what the work wrote
};

/// @brief Runs work in a forked child and returns what it wrote.
/// Contract:
/// - the child resets its peak resident set first, runs work, reports and leaves with _exit (no
///   atexit handlers, no stdio flush);
/// - an OptionError, InputError or SolverError that work throws is re-raised in the caller as
///   the same type with the same message (and field); any other exception as std::runtime_error;
/// - a child killed by a signal, or one that exits without a whole message, gives
///   reported = false and the reason in failure ("the measuring process died (signal 9)");
/// @throws SolverError when the pipe or the fork cannot be made.
IsolatedRun run_isolated(const std::function<void(MessageWriter&)>& work);

}  // namespace ordo::detail
