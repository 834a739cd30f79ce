#pragma once
// Child processes for multi-process tests: spawn a program with arguments, wait for it
// with a timeout, kill it. Output goes to a file so a failing test can show it.

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace teleop::testing {

class ChildProcess {
 public:
  // Starts `program` with `args`; stdout and stderr go to `log_path` (or are inherited).
  ChildProcess(const std::string& program, const std::vector<std::string>& args,
               const std::string& log_path = "");
  ~ChildProcess();  // SIGKILLs the child if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  // Waits up to `timeout`; returns the exit code, 128+signal if killed by a signal, or -1
  // on timeout (the child is left running).
  int wait(std::chrono::milliseconds timeout);
  void signal(int sig);
  // SIGTERM, then SIGKILL after `grace`; returns the exit status as wait().
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  std::string output() const;  // contents of the log file
  // What a running child is doing, for a failure message: its scheduler state and CPU time
  // and, per thread, name, state and the kernel function it waits in (/proc/<pid>/task), e.g.
  // "pid 812 S, cpu 0.41 s; threads: teleop-station S futex_wait_queue, dds-vendor S do_sys_poll".
  // "" once it has exited.
  std::string describe();

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  std::string log_path_;
};

// Path of a built program: $TELEOP_BINARY_DIR/<relative>, or <relative> if unset.
std::string binary_path(const std::string& relative);
std::string source_path(const std::string& relative);
// A fresh temporary directory for one test.
std::string make_temp_dir(const std::string& tag);

}  // namespace teleop::testing
