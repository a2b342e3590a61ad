#include "fieldray/util/temp_files.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "fieldray/util/error.h"

namespace fieldray {
namespace {

constexpr int kSlots = 64;  // outputs of one command; more are written, just not guarded
std::atomic<char*> g_temporaryFiles[kSlots];

extern "C" void removeTemporaryFilesAndReraise(int signal) {
  for (auto& slot : g_temporaryFiles)
    if (const char* path = slot.load()) ::unlink(path);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

}  // namespace

TemporaryFileGuard::TemporaryFileGuard(const std::string& path) {
  char* copy = ::strdup(path.c_str());
  if (!copy) return;
  for (int i = 0; i < kSlots; ++i) {
    char* expected = nullptr;
    if (g_temporaryFiles[i].compare_exchange_strong(expected, copy)) {
      slot_ = i;
      return;
    }
  }
  std::free(copy);
}

TemporaryFileGuard::~TemporaryFileGuard() {
  if (slot_ >= 0) std::free(g_temporaryFiles[slot_].exchange(nullptr));
}

void removeTemporaryFilesOnSignal() {
  static_assert(std::atomic<char*>::is_always_lock_free, "the handler reads the table");
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction previous {};
    ::sigaction(signal, nullptr, &previous);
    if (previous.sa_handler == SIG_IGN) continue;  // e.g. nohup, or a shell's background job
    struct sigaction action {};
    action.sa_handler = removeTemporaryFilesAndReraise;
    sigemptyset(&action.sa_mask);
    ::sigaction(signal, &action, nullptr);
  }
}

PrivateFolder::PrivateFolder() {
  std::string pattern = (std::filesystem::temp_directory_path() / "fieldray-XXXXXX").string();
  if (!::mkdtemp(pattern.data()))
    throw InputError(
        pattern, "",
        std::string("cannot make a private temporary folder: ") + std::strerror(errno));
  path_ = pattern;
}

PrivateFolder::~PrivateFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace fieldray
