#include "io/process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include "io/atomic_file.hpp"

extern char** environ;

namespace vservo {

Subprocess::Subprocess(const std::vector<std::string>& argv) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw OutputError(argv[0] + ": cannot start (" + reason(errno) + ")");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int err = ::posix_spawnp(&pid_, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[0]);
  if (err != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw OutputError(argv[0] + ": cannot start (" + reason(err) +
                      (err == ENOENT ? "; install it: apt-get install " + argv[0] : std::string()) + ")");
  }
  in_ = fds[1];
}

Subprocess::~Subprocess() {
  if (pid_ > 0) finish();
}

bool Subprocess::write(std::string_view bytes) {
  return write_all(in_, bytes) == 0;  // EPIPE (SIGPIPE ignored by the caller): it stopped
}

int Subprocess::finish() {
  if (in_ >= 0) ::close(in_);
  in_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace vservo
