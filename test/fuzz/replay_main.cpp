// Replays saved inputs through a harness without libFuzzer (GCC builds, ctest):
//   fuzz-replay-NAME PATH...   every regular file under each PATH (recursively, sorted).
// Each input runs in a child process, so one crash does not hide the inputs after it; the
// child is killed past 2 GiB resident or 30 s, so an input that explodes fails instead of
// swapping.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
namespace fs = std::filesystem;

constexpr long kMemoryMiB = 2048;
constexpr auto kTimeLimit = std::chrono::seconds(30);

// Resident memory of a process; the parent watches it because no rlimit can cap a child
// under ASan (its shadow reserves terabytes of address space).
long resident_mib(pid_t pid) {
  std::ifstream statm("/proc/" + std::to_string(pid) + "/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * sysconf(_SC_PAGESIZE) / (1L << 20);
}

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
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    std::fflush(nullptr);
    _exit(0);
  }
  const auto start = std::chrono::steady_clock::now();
  const char* killed = nullptr;
  int status = 0;
  using std::chrono::microseconds;
  for (microseconds poll(200);; poll = std::min(poll * 2, microseconds(50'000))) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {
      std::perror("waitpid");
      return 1;
    }
    if (!killed && resident_mib(pid) > kMemoryMiB) killed = "out of memory";
    if (!killed && std::chrono::steady_clock::now() - start > kTimeLimit) killed = "timeout";
    if (killed) kill(pid, SIGKILL);
    std::this_thread::sleep_for(poll);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return 0;
  if (WIFSIGNALED(status))
    std::printf("FAIL %s: %s\n", file.c_str(), killed ? killed : strsignal(WTERMSIG(status)));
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
