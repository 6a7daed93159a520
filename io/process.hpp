#pragma once
// A helper program (ffmpeg) started from an argument vector, never through a shell: no user
// text is ever parsed as a command. We write its standard input; its output is discarded.

#include <string>
#include <string_view>
#include <sys/types.h>
#include <vector>

namespace vservo {

class Subprocess {
 public:
  // Throws OutputError when `argv[0]` cannot be started (not installed: ENOENT).
  explicit Subprocess(const std::vector<std::string>& argv);
  ~Subprocess();  // closes the input and waits, if not done
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  bool write(std::string_view bytes);  // false once the program has stopped reading
  int finish();                        // closes its input, waits: the exit status (-1: killed)

 private:
  pid_t pid_ = -1;
  int in_ = -1;
};

}  // namespace vservo
