// Resident memory of the real actpermoma-server while it runs episodes of the internal
// simulator: the server is started as a child on a free port with a fresh database, N episodes
// (complex scenes, ActPerMoMa, 30-view budget) are started at once over REST, and its VmRSS is
// sampled every 50 ms until they end. Prints the idle, map-loaded and peak figures.
//   bench_server_memory [episodes=4] [reachability map file]
#include <chrono>
#include <utility>  // before Boost.Asio, whose awaitable.hpp uses std::exchange
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

namespace {

namespace beast = boost::beast;
namespace http = beast::http;

struct Reply {
  int status = 0;
  std::string body;
};

Reply call(std::uint16_t port, http::verb verb, const std::string& target, const std::string& body = "") {
  boost::asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  http::request<http::string_body> req(verb, target, 11);
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));  // the server checks it
  if (!body.empty()) req.set(http::field::content_type, "application/json");
  req.body() = body;
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  return {static_cast<int>(res.result_int()), res.body()};
}

double residentMiB(pid_t pid, const char* key = "VmRSS:") {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::string(key).size())) / 1024.0;
  return 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  const int episodes = argc > 1 ? std::stoi(argv[1]) : 4;
  char dir_template[] = "/tmp/apm_bench_memory_XXXXXX";
  const std::string dir = mkdtemp(dir_template);
  std::vector<std::string> args{APM_SERVER_BINARY, "--port", "0", "--threads", std::to_string(episodes),
                                "--db", dir + "/server.sqlite"};
  if (argc > 2) args.insert(args.end(), {"--reachability", argv[2]});
  int out[2];
  if (pipe(out) != 0) return 1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    std::vector<char*> argv_child;
    for (std::string& a : args) argv_child.push_back(a.data());
    argv_child.push_back(nullptr);
    execv(APM_SERVER_BINARY, argv_child.data());
    _exit(127);
  }
  close(out[1]);
  FILE* from_server = fdopen(out[0], "r");
  char line[1024] = {};
  if (!fgets(line, sizeof line, from_server)) return 1;
  const std::string first(line);
  const std::uint16_t port = static_cast<std::uint16_t>(std::stoi(first.substr(first.find("127.0.0.1:") + 10)));
  const double idle = residentMiB(pid);
  std::vector<std::string> ids;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < episodes; ++i) {
    const std::string body = R"({"scene": {"kind": "complex", "seed": )" + std::to_string(100 + i) +
                             R"(}, "policy": "actpermoma"})";
    Reply r;
    for (int tries = 0; tries < 600 && (r = call(port, http::verb::post, "/api/episodes", body)).status == 503; ++tries)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (r.status != 201) {
      std::cerr << "POST /api/episodes: " << r.status << " " << r.body << "\n";
      kill(pid, SIGKILL);
      return 1;
    }
    ids.push_back(nlohmann::json::parse(r.body)["id"]);
  }
  const double loaded = residentMiB(pid);
  double peak = loaded;
  for (bool active = true; active;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    peak = std::max(peak, residentMiB(pid));
    active = false;
    for (const std::string& id : ids) {
      const auto v = nlohmann::json::parse(call(port, http::verb::get, "/api/episodes/" + id).body);
      active = active || v["status"] == "queued" || v["status"] == "running";
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double hwm = residentMiB(pid, "VmHWM:");
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  std::filesystem::remove_all(dir);
  std::printf("server resident memory, %d ActPerMoMa episodes at once (complex scenes, %d workers):\n",
              episodes, episodes);
  std::printf("  idle %.1f MiB, with the map loaded and episodes started %.1f MiB, peak sampled %.1f MiB, "
              "VmHWM %.1f MiB; episodes took %.1f s\n",
              idle, loaded, peak, hwm, wall_s);
  return 0;
}
