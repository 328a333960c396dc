#pragma once
// The studio's HTTP server (docs/studio.md): cpp-httplib serving the page and the JSON API over
// plain HTTP on a loopback address, every request checked first (request_checks.hpp), runs in a
// RunQueue, auto-tunes in TuneJobs, requests on a bounded pool of threads.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "io/json.hpp"
#include "studio/page_files.hpp"
#include "studio/run_queue.hpp"
#include "studio/tune_jobs.hpp"

#include <httplib.h>
// httplib.h includes <resolv.h>, whose macro _res would rewrite Eigen's parameters of that name
// in any Eigen header included after this one.
#undef _res

namespace bipedsim::studio {

inline constexpr int kRequestThreads = 16;

struct StudioOptions {
  std::filesystem::path workspace = ".";  ///< the files it may read and write
  std::string host = "127.0.0.1";
  int port = 0;                           ///< 0: a free one
  std::string token;                      ///< empty: new_token()
  std::string version;                    ///< GET /api/health's
  /// A run nobody asks about (GET /api/runs/ID, its log or summary) for this long is cancelled,
  /// and so is an auto-tune job nobody polls.
  double client_timeout_s = kDefaultClientTimeout_s;
  /// Opened by the page first (a scenario or a run folder in the workspace); "" for none.
  std::string initial_path;
  /// The page's files (index.html, js/, vendor/), read when the server starts (page_files.hpp).
  std::filesystem::path page_folder;
};

/// Whether `host` is a loopback address (127.0.0.0/8, ::1, localhost).
bool loopback_host(const std::string& host);

class StudioServer {
 public:
  /// Binds the port (InputError when it cannot, or the workspace is no folder).
  explicit StudioServer(StudioOptions options);
  ~StudioServer();  ///< stop()
  StudioServer(const StudioServer&) = delete;
  StudioServer& operator=(const StudioServer&) = delete;

  int port() const { return port_; }
  const std::string& token() const { return options_.token; }
  const std::filesystem::path& workspace() const { return options_.workspace; }
  /// http://127.0.0.1:PORT/?token=TOKEN, what the command prints.
  std::string url() const;

  /// Serves until stop(). Returns false when listening failed.
  bool serve();
  /// Cancels every run and waits for them to write their files, then stops serving.
  void stop();

 private:
  void add_routes();
  void add_page_routes();
  void add_tune_routes();
  void add_run_routes();
  void add_walk_routes();
  void add_file_routes();
  void add_robot_routes();
  /// The model file a Robot request names: "path" (a model), or "scenario" with "set" (its
  /// model: as the loader resolves it, overrides applied), confined; both fields taken out.
  std::filesystem::path model_file_of(Json& body) const;
  /// POST /api/runs {"folder"}: the run folder opened as a finished run; its id.
  std::string open_run_folder(const std::filesystem::path& folder);

  StudioOptions options_;
  int port_ = 0;
  PageFiles page_;
  httplib::Server http_;
  RunQueue runs_;
  TuneJobs tunes_;
};

}  // namespace bipedsim::studio
