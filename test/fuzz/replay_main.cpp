// Replays saved inputs through a harness without libFuzzer (GCC builds, ctest):
//   fuzz-replay-NAME PATH...   every regular file under each PATH (recursively, sorted).
// Each input runs in a child process, so one crash does not hide the inputs after it; the
// child's memory and time are capped, so an input that explodes fails instead of swapping.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

#if defined(__SANITIZE_ADDRESS__)
#define VSERVO_REPLAY_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VSERVO_REPLAY_ASAN 1
#endif
#endif

#ifdef VSERVO_REPLAY_ASAN
// ASan reserves terabytes of address space, so RLIMIT_AS cannot cap it: its own RSS watch can.
extern "C" const char* __asan_default_options() { return "hard_rss_limit_mb=2048"; }
#endif

namespace {
namespace fs = std::filesystem;

constexpr unsigned kSecondsPerInput = 60;
constexpr rlim_t kMemoryBytes = rlim_t{2} << 30;

int run_one(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    return 1;
  }
  if (pid == 0) {
#ifndef VSERVO_REPLAY_ASAN
    const rlimit mem{kMemoryBytes, kMemoryBytes};
    setrlimit(RLIMIT_AS, &mem);
#endif
    alarm(kSecondsPerInput);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    std::fflush(nullptr);
    _exit(0);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return 0;
  if (WIFSIGNALED(status))
    std::printf("FAIL %s: %s\n", file.c_str(),
                WTERMSIG(status) == SIGALRM ? "timeout" : strsignal(WTERMSIG(status)));
  else
    std::printf("FAIL %s: exit code %d\n", file.c_str(), WEXITSTATUS(status));
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const fs::path p = argv[i];
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "replay: no such file or directory: %s\n", argv[i]);
      return 2;
    }
  }
  std::sort(files.begin(), files.end());
  int failed = 0;
  for (const auto& f : files) failed += run_one(f);
  std::printf("replay: %zu inputs, %d failed\n", files.size(), failed);
  return failed ? 1 : 0;
}
