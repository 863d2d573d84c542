// Runs a program with its stderr on a pseudo-terminal (POSIX posix_openpt(3)), so that output
// meant for a terminal only (progress lines) can be tested; stdout and stdin go to /dev/null. No
// shell: the argument vector goes to posix_spawn(3) as it is.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace hfgrid::test {

struct PtyResult {
  int code = -1;    ///< exit status, or -1 when the program did not exit normally
  std::string tty;  ///< everything written to the terminal (stderr)
};

inline PtyResult run_with_tty_stderr(const std::vector<std::string>& argv) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0)
    throw std::runtime_error("posix_openpt failed");
  const char* slave_name = ::ptsname(master);
  if (!slave_name) throw std::runtime_error("ptsname failed");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, slave_name, O_RDWR | O_NOCTTY, 0);
  posix_spawn_file_actions_addclose(&fa, master);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    ::close(master);
    throw std::runtime_error("posix_spawn failed for " + argv.front());
  }
  PtyResult out;
  char buf[4096];
  // read until the child has exited and the terminal is drained (EIO once no slave is open)
  for (;;) {
    pollfd p{master, POLLIN, 0};
    const int ready = ::poll(&p, 1, 200);
    if (ready > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) {
        out.tty.append(buf, static_cast<std::size_t>(n));
        continue;
      }
    }
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      for (ssize_t n;
           ::poll(&p, 1, 0) > 0 && (p.revents & POLLIN) && (n = ::read(master, buf, sizeof buf)) > 0;)
        out.tty.append(buf, static_cast<std::size_t>(n));
      out.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      break;
    }
    if (ready > 0 && (p.revents & (POLLHUP | POLLERR)) && !(p.revents & POLLIN)) ::usleep(10000);
  }
  ::close(master);
  return out;
}

}  // namespace hfgrid::test
