#pragma once
// Test and benchmark helper: MJCF text -> a MuJoCo model and data, owned by RAII handles.
// Used by tests/mujoco_crosscheck_test.cpp and bench/dynamics_bench.cpp (one copy, here).
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace bipedsim::testing {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Compiles MJCF text with MuJoCo (through a unique temporary file, removed again). Throws
/// std::runtime_error with MuJoCo's message when it does not compile.
inline MjModelPtr load_mjcf_string(const std::string& xml) {
  std::string path =
      (std::filesystem::temp_directory_path() / "bipedsim_mjcf_XXXXXX.xml").string();
  const int fd = mkstemps(path.data(), 4);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for the MJCF text");
  close(fd);
  {
    std::ofstream out(path, std::ios::binary);
    out << xml;
    if (!out) {
      std::remove(path.c_str());
      throw std::runtime_error("cannot write the MJCF text to " + path);
    }
  }
  char error[1024] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::remove(path.c_str());
  if (model == nullptr) throw std::runtime_error(std::string("MuJoCo rejected the MJCF: ") + error);
  return MjModelPtr(model);
}

inline MjDataPtr make_data(const mjModel* model) { return MjDataPtr(mj_makeData(model)); }

}  // namespace bipedsim::testing
