#pragma once
// Runs the bipedsim executable (BIPEDSIM_EXECUTABLE) as a user would, for the command-line tests:
// its exit code, stdout and stderr, each test program in its own temporary folders.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <functional>
#include <string>

namespace bipedsim::cli_test {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh, empty folder <tmp>/bipedsim_<tree>_<program>_<name>, where tree tells this build
/// tree's tests from another's (a hash of the executable's path): two trees' suites run at once
/// (a release and a sanitized tree, two worktrees) never share a folder.
inline fs::path temp_dir(const std::string& program, const std::string& name) {
  static const std::string tree =
      std::to_string(std::hash<std::string>{}(BIPEDSIM_EXECUTABLE) % 1000000007u);
  const fs::path dir =
      fs::temp_directory_path() / ("bipedsim_" + tree + "_" + program + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// The shell command that runs `bipedsim ARGS` with stdout and stderr to files in `dir`.
inline std::string command_line(const fs::path& dir, const std::string& args) {
  return std::string("'") + BIPEDSIM_EXECUTABLE + "' " + args + " >'" +
         (dir / "stdout").string() + "' 2>'" + (dir / "stderr").string() + "'";
}

inline Outcome outcome(int status, const fs::path& dir) {
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(dir / "stdout");
  o.err = slurp(dir / "stderr");
  return o;
}

/// Runs `bipedsim ARGS` (ARGS as a shell would split them).
inline Outcome run(const std::string& program, const std::string& name, const std::string& args) {
  const fs::path dir = temp_dir(program, "io_" + name);
  return outcome(std::system(command_line(dir, args).c_str()), dir);
}

/// A bipedsim started in the background, for tests that send it a signal.
struct Started {
  pid_t pid = -1;  ///< bipedsim's own (the shell execs it)
  fs::path dir;    ///< holds its stdout and stderr
};

inline Started start(const std::string& program, const std::string& name,
                     const std::string& args) {
  Started s{-1, temp_dir(program, "io_" + name)};
  const std::string command = "exec " + command_line(s.dir, args);
  s.pid = fork();
  if (s.pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return s;
}

/// Waits for a started bipedsim to end; after timeout_s it is killed and exit_code is -1.
inline Outcome wait(const Started& s, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(s.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(s.pid, SIGKILL);
      waitpid(s.pid, &status, 0);
      break;
    }
    usleep(10000);
  }
  return outcome(status, s.dir);
}

}  // namespace bipedsim::cli_test
