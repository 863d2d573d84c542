#include "hfgrid/core/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hfgrid/core/error.h"

extern char** environ;

namespace hfgrid {

std::string ProcessResult::describe() const {
  if (signal != 0) return "killed by signal " + std::to_string(signal);
  return "exit status " + std::to_string(exit_code);
}

namespace {

/// This process's environment with `overrides` ("NAME=value") replacing entries of the same name.
std::vector<std::string> merged_environment(const std::vector<std::string>& overrides) {
  std::vector<std::string> env;
  auto name_of = [](const std::string& e) { return e.substr(0, e.find('=')); };
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    bool replaced = false;
    for (const auto& o : overrides) replaced = replaced || name_of(o) == name_of(entry);
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), overrides.begin(), overrides.end());
  return env;
}

/// Closes a file descriptor at scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  void close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options) {
  if (argv.empty() || argv[0].empty()) throw Error("run_process: no program given");
  std::vector<std::string> args = argv;
  std::vector<std::string> env = merged_environment(options.env);
  std::vector<char*> argp, envp;
  for (auto& a : args) argp.push_back(a.data());
  argp.push_back(nullptr);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string& program = args[0];

  Fd read_end, write_end, file;
  if (options.capture_output) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      throw Error("cannot start " + program + ": pipe: " + std::strerror(errno));
    read_end.fd = fds[0];
    write_end.fd = fds[1];
  } else if (options.output_file) {
    file.fd =
        ::open(options.output_file->c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (file.fd < 0)
      throw Error("cannot start " + program + ": cannot open " + *options.output_file + ": " +
                  std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  int rc = 0;
  if (!options.working_dir.empty())
    rc = posix_spawn_file_actions_addchdir_np(&fa, options.working_dir.c_str());
  const int out_fd = options.capture_output ? write_end.fd : options.output_file ? file.fd : STDERR_FILENO;
  if (rc == 0) rc = posix_spawn_file_actions_adddup2(&fa, out_fd, STDOUT_FILENO);
  if (rc == 0 && out_fd != STDERR_FILENO) rc = posix_spawn_file_actions_adddup2(&fa, out_fd, STDERR_FILENO);
  pid_t pid = -1;
  if (rc == 0)
    rc = options.search_path ? ::posix_spawnp(&pid, program.c_str(), &fa, nullptr, argp.data(), envp.data())
                             : ::posix_spawn(&pid, program.c_str(), &fa, nullptr, argp.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  write_end.close();
  file.close();
  if (rc != 0) throw Error("cannot start " + program + ": " + std::strerror(rc));

  ProcessResult result;
  if (options.capture_output) {
    // Read to the end (the child may print more than a pipe holds), keeping only the tail.
    char buf[1 << 14];
    for (;;) {
      const ssize_t n = ::read(read_end.fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      result.output.append(buf, static_cast<std::size_t>(n));
      if (result.output.size() > 2 * options.max_output_bytes)
        result.output.erase(0, result.output.size() - options.max_output_bytes);
    }
    if (result.output.size() > options.max_output_bytes)
      result.output.erase(0, result.output.size() - options.max_output_bytes);
  }
  int status = 0;
  pid_t w = -1;
  do {
    w = ::waitpid(pid, &status, 0);
  } while (w < 0 && errno == EINTR);
  if (w < 0) throw Error(program + " could not be waited for: " + std::strerror(errno));
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

}  // namespace hfgrid
