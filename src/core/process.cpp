#include "ris/core/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include "ris/core/error.h"

extern char** environ;

namespace ris {

int run_quietly(const std::vector<std::string>& argv) { return run_logged(argv, "/dev/null"); }

int run_logged(const std::vector<std::string>& argv, const std::string& log) {
  if (argv.empty() || argv[0].empty()) throw InputError("run: no program to run");
  // A log that cannot be written is said as such, not as a program that cannot start.
  if (const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644); fd < 0)
    throw EnvironmentError("run: cannot write the log '" + log + "' of '" + argv[0] + "'");
  else
    ::close(fd);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t quiet;
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&quiet, 1, 2);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &quiet, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&quiet);
  if (spawned != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

}  // namespace ris
