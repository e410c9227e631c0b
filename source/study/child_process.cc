#include <riprap/study/child_process.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char **environ;

namespace riprap {
  ChildExit run_child_process(const std::vector<std::string> &arguments,
                              const std::string              &log_file,
                              const double                    time_limit)
  {
    std::vector<char *> argv;
    for (const auto &argument : arguments)
      argv.push_back(const_cast<char *>(argument.c_str()));
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(
      &actions, STDOUT_FILENO, log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
    pid_t     pid;
    const int failed =
      posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (failed != 0)
      throw std::runtime_error("cannot start " + arguments[0] + ": " +
                               std::strerror(failed));

    using clock      = std::chrono::steady_clock;
    const auto start = clock::now();
    ChildExit  exit;
    int        wait_status = 0;
    bool       killed      = false;
    while (true)
      {
        const pid_t done = waitpid(pid, &wait_status, WNOHANG);
        if (done == pid)
          break;
        if (done < 0 && errno != EINTR)
          throw std::runtime_error("lost the child process " + arguments[0]);
        const double seconds =
          std::chrono::duration<double>(clock::now() - start).count();
        if (time_limit > 0 && seconds > time_limit && !exit.timed_out)
          {
            exit.timed_out = true;
            kill(pid, SIGTERM);
          }
        if (exit.timed_out && !killed && seconds > time_limit + 10)
          {
            killed = true;
            kill(pid, SIGKILL);
          }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    if (WIFEXITED(wait_status))
      exit.status = WEXITSTATUS(wait_status);
    else if (WIFSIGNALED(wait_status))
      exit.signal = WTERMSIG(wait_status);
    return exit;
  }
} // namespace riprap
