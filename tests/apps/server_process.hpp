#pragma once
// The real actpermoma-server executable as a child process: started on a free port (read from
// the URL it prints first), stopped by a signal of the test's choosing.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace apm::app::test {

// A small reachability map (20,000 samples per arm, about 2 s to build), made once per test
// process in its own temp folder (removed at exit): the server tests need a map to run
// episodes, not a good one, and a fresh checkout has none.
class SmallMap {
 public:
  SmallMap() {
    std::string dir = (std::filesystem::temp_directory_path() / "apm_small_map_XXXXXX").string();
    if (mkdtemp(dir.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir_ = dir;
    file_ = dir + "/reachability_tiago_dual.bin";
    const std::string command = std::string(APM_REACHABILITY_BUILD_BINARY) + " --out " + file_ +
                                " --samples 20000 --ik-fill-s 0 --threads 1 > " + dir + "/build.log 2>&1";
    if (std::system(command.c_str()) != 0) throw std::runtime_error("could not build " + file_);
  }
  ~SmallMap() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SmallMap(const SmallMap&) = delete;
  SmallMap& operator=(const SmallMap&) = delete;
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::filesystem::path dir_;
  std::string file_;
};

inline const std::string& smallMapPath() {
  static const SmallMap map;
  return map.file();
}

class ServerProcess {
 public:
  explicit ServerProcess(std::vector<std::string> args) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      std::vector<char*> argv{const_cast<char*>(APM_SERVER_BINARY)};
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(APM_SERVER_BINARY, argv.data());
      _exit(127);
    }
    close(out[1]);
    stdout_ = fdopen(out[0], "r");
    const std::string first = line();
    const auto at = first.find("http://127.0.0.1:");
    if (at != std::string::npos) port_ = static_cast<std::uint16_t>(std::stoi(first.substr(at + 17)));
  }
  ~ServerProcess() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (stdout_) fclose(stdout_);
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // 0 when the server did not print its URL.
  [[nodiscard]] std::uint16_t port() const { return port_; }
  // The next line of its standard output ("" at the end).
  std::string line() {
    char buf[1024] = {};
    return stdout_ && fgets(buf, sizeof buf, stdout_) ? std::string(buf) : std::string();
  }
  // Sends the signal and waits; returns the wait status.
  int signalAndWait(int sig) {
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    return status;
  }

 private:
  pid_t pid_ = -1;
  FILE* stdout_ = nullptr;
  std::uint16_t port_ = 0;
  bool reaped_ = false;
};

}  // namespace apm::app::test
