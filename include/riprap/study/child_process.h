#pragma once

#include <string>
#include <vector>

namespace riprap {
  /// How a child process ended.
  struct ChildExit
  {
    /// The exit status; -1 where a signal ended it.
    int status = -1;
    /// The signal that ended it, 0 where it exited.
    int signal = 0;
    /// Whether it ran past its time limit (it was then stopped as described below).
    bool timed_out = false;
  };

  /**
   * Run @p arguments (the program first, found on the PATH where it has no '/') with
   * standard output and error going to @p log_file, and wait for it. Past
   * @p time_limit seconds (0: none) it gets SIGTERM, so that a riprap run writes a
   * checkpoint, and SIGKILL ten seconds later. Throws std::runtime_error where the
   * program cannot be started.
   */
  ChildExit run_child_process(const std::vector<std::string> &arguments,
                              const std::string              &log_file,
                              double                          time_limit);
} // namespace riprap
