// Studio bench: the latency of POST /api/tune/servo at the paper's rig (20 s at 1 ms, its
// gains; each request's kp nudged by a slider step, so every one simulates) with 8 concurrent
// clients against an in-process server, as issue 19's target reads it: a slider move to a
// redrawn step response, p95 <= 100 ms. Prints p50/p95 for 1 client and for 8; run by hand,
// never by ctest (a benchmark is no timed test):
//   build/bench/studio_bench [--requests N (each client; default 25)] [--max-points N (6000)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "studio/server.hpp"

namespace {

using bipedsim::studio::StudioOptions;
using bipedsim::studio::StudioServer;

struct Latency {
  std::vector<double> ms;
  int failed = 0;
};

// `clients` threads, each sending `requests` tune requests one after the other.
Latency measure(const StudioServer& server, int clients, int requests, int max_points) {
  std::vector<Latency> each(clients);
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c)
    threads.emplace_back([&, c] {
      httplib::Client client("127.0.0.1", server.port());
      // As chromium asks: httplib would answer with brotli, unless the server says otherwise.
      client.set_default_headers({{"X-Studio-Token", server.token()},
                                  {"Accept-Encoding", "gzip, deflate, br"}});
      client.set_read_timeout(60, 0);
      for (int i = 0; i < requests; ++i) {
        const double kp = 241.0 * (1.0 + 1e-3 * (c * requests + i));  // a slider move each
        const std::string body =
            fmt::format(R"({{"kp": {}, "kd": 110, "ki": 55, "max_points": {}}})", kp, max_points);
        const auto start = std::chrono::steady_clock::now();
        const auto r = client.Post("/api/tune/servo", body, "application/json");
        const auto end = std::chrono::steady_clock::now();
        if (!r || r->status != 200) ++each[c].failed;
        each[c].ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
      }
    });
  for (auto& t : threads) t.join();
  Latency all;
  for (const auto& l : each) {
    all.ms.insert(all.ms.end(), l.ms.begin(), l.ms.end());
    all.failed += l.failed;
  }
  std::sort(all.ms.begin(), all.ms.end());
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  int requests = 25, max_points = 6000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--requests") requests = std::atoi(argv[i + 1]);
    else if (flag == "--max-points") max_points = std::atoi(argv[i + 1]);
  }
  StudioOptions options;
  options.workspace = std::filesystem::temp_directory_path();
  options.version = "bench";
  StudioServer server(options);
  std::thread serving([&] { server.serve(); });
  measure(server, 1, 3, max_points);  // warm up
  for (const int clients : {1, 8}) {
    const Latency l = measure(server, clients, requests, max_points);
    const std::size_t n = l.ms.size();
    std::printf("tune servo (paper's rig, max_points %d), %d client%s x %d requests: p50 %.1f ms, "
                "p95 %.1f ms, max %.1f ms%s\n", max_points, clients, clients > 1 ? "s" : "",
                requests, l.ms[n / 2], l.ms[std::min(n - 1, n * 95 / 100)], l.ms.back(),
                l.failed ? fmt::format(" ({} FAILED)", l.failed).c_str() : "");
  }
  server.stop();
  serving.join();
  return 0;
}
