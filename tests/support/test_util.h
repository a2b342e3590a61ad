// Shared helpers for the tests: a temporary folder per test, raw files, scene JSON, and the
// path of the real data (tests that need it skip when it is absent).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fieldray::test {

namespace fs = std::filesystem;

/// A fresh folder, removed with its contents at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("fieldray-" + std::string(info->test_suite_name()) + "-" +
                                         info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

/// Writes float32 little-endian samples of f(i, j, k), x fastest.
inline void writeRawFloat(const std::string& path, int nx, int ny, int nz,
                          const std::function<double(int, int, int)>& f) {
  std::ofstream out(path, std::ios::binary);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const float v = float(f(i, j, k));
        out.write(reinterpret_cast<const char*>(&v), sizeof v);
      }
}

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// A whole file's bytes.
inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The value of `key` in image metadata (a list of key, value pairs), or "(none)".
template <class Metadata>
std::string metadataValue(const Metadata& metadata, const std::string& key) {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  return "(none)";
}

/// stdout of `fieldray info FILE` (exit status asserted 0), through a file in `dir`.
inline std::string infoOf(const TempDir& dir, const std::string& file) {
  const std::string out = dir.file("info.txt");
  EXPECT_EQ(std::system((std::string(FIELDRAY_BINARY) + " info " + file + " > " + out).c_str()), 0);
  return readText(out);
}

/// ../shared/data beside the checkout, or empty when absent.
inline std::string sharedData(const std::string& relative) {
  const fs::path p = fs::path(FIELDRAY_SOURCE_DIR) / ".." / "shared" / "data" / relative;
  return fs::exists(p) ? p.lexically_normal().string() : std::string();
}

/// Runs the fieldray binary with `args`; returns the exit status, stderr in `err`.
inline int runFieldray(const std::string& args, std::string* err = nullptr,
                       const std::string& errFile = "") {
  const std::string errPath =
      errFile.empty()
          ? (fs::temp_directory_path() / ("fieldray-stderr-" + std::to_string(::getpid()))).string()
          : errFile;
  const std::string cmd =
      std::string(FIELDRAY_BINARY) + " " + args + " 2>" + errPath + " >/dev/null";
  const int status = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(errPath);
    err->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs the fieldray binary with `args`; returns its stdout, the exit status in `rc`.
inline std::string stdoutOfFieldray(const std::string& args, int& rc) {
  const std::string outPath =
      (fs::temp_directory_path() / ("fieldray-stdout-" + std::to_string(::getpid()))).string();
  const int status = std::system(
      (std::string(FIELDRAY_BINARY) + " " + args + " >" + outPath + " 2>/dev/null").c_str());
  rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(outPath);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Runs `fieldray args` and expects exit 2 and one `fieldray: error:` line that mentions every
/// string of `mentions`.
inline void expectRejected(const std::string& args, const std::vector<std::string>& mentions) {
  std::string err;
  EXPECT_EQ(runFieldray(args, &err), 2) << args << "\n" << err;
  EXPECT_EQ(err.rfind("fieldray: error: ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  for (const auto& m : mentions)
    EXPECT_NE(err.find(m), std::string::npos) << "'" << m << "' not in: " << err;
}

}  // namespace fieldray::test
