#include "process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace teleop::testing {

ChildProcess::ChildProcess(const std::string& program, const std::vector<std::string>& args,
                           const std::string& log_path)
    : log_path_(log_path) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // Built before fork(): the child only calls async-signal-safe functions until exec.
  const std::string exec_failed = "ChildProcess: cannot execute '" + program + "': ";
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    if (!log_path.empty()) {
      const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
      }
    }
    execv(program.c_str(), argv.data());
    // Say so in the log: a child that never ran would otherwise show an empty output.
    const char* why = std::strerror(errno);
    (void)!::write(2, exec_failed.data(), exec_failed.size());
    (void)!::write(2, why, std::strlen(why));
    (void)!::write(2, "\n", 1);
    _exit(127);
  }
}

ChildProcess::~ChildProcess() {
  if (!reaped_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
  }
}

bool ChildProcess::running() {
  if (reaped_) return false;
  const pid_t r = waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) reaped_ = true;
  return !reaped_;
}

int ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() > until) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

void ChildProcess::signal(int sig) {
  if (!reaped_) kill(pid_, sig);
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  signal(SIGTERM);
  int rc = wait(grace);
  if (rc == -1) {
    signal(SIGKILL);
    rc = wait(std::chrono::milliseconds(2000));
  }
  return rc;
}

namespace {
std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}
// /proc/.../stat: "pid (comm) S ppid ... utime stime ..." (proc(5)); comm may hold spaces.
struct ProcStat {
  char state = '?';
  double cpu_s = 0;
};
ProcStat proc_stat(const std::string& path) {
  ProcStat s;
  const std::string line = first_line(path);
  const auto close = line.rfind(')');
  if (close == std::string::npos) return s;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  rest >> s.state;
  for (int i = 4; i <= 13; ++i) rest >> field;  // ppid .. cmajflt (fields 4-13)
  double utime = 0, stime = 0;
  rest >> utime >> stime;
  s.cpu_s = (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  return s;
}
}  // namespace

std::string ChildProcess::describe() {
  if (!running()) return "";
  const std::string proc = "/proc/" + std::to_string(pid_);
  const ProcStat p = proc_stat(proc + "/stat");
  char head[96];
  std::snprintf(head, sizeof head, "pid %d %c, cpu %.2f s; threads:", static_cast<int>(pid_), p.state, p.cpu_s);
  std::string out = head;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator(proc + "/task", ec)) {
    const std::string t = task.path().string();
    out += " " + first_line(t + "/comm") + " " + proc_stat(t + "/stat").state + " " + first_line(t + "/wchan") + ",";
  }
  if (out.back() == ',') out.pop_back();
  return out;
}

std::string ChildProcess::output() const {
  if (log_path_.empty()) return "";
  std::ifstream in(log_path_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string binary_path(const std::string& relative) {
  const char* dir = std::getenv("TELEOP_BINARY_DIR");
  return dir ? std::string(dir) + "/" + relative : relative;
}

std::string source_path(const std::string& relative) {
  const char* dir = std::getenv("TELEOP_SOURCE_DIR");
  return dir ? std::string(dir) + "/" + relative : relative;
}

std::string make_temp_dir(const std::string& tag) {
  std::string templ = "/tmp/teleop-" + tag + "-XXXXXX";
  if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed for " + templ);
  return templ;
}

}  // namespace teleop::testing
