#pragma once
// A private temporary folder per test, removed at the end.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace teleop::log::test {

class TempDir {
 public:
  // `in_memory`: under /dev/shm when it exists, for tests that write thousands of files.
  explicit TempDir(bool in_memory = false) {
    std::filesystem::path base = std::filesystem::temp_directory_path();
    if (in_memory && std::filesystem::is_directory("/dev/shm")) base = "/dev/shm";
    std::string pattern = (base / "teleop_log_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) std::abort();
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace teleop::log::test
