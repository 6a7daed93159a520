#pragma once
// An output file that appears under its final name only when complete: writes go to a
// temporary file beside it, commit() renames it; destroyed without commit, it leaves nothing.

#include <cstdio>
#include <filesystem>
#include <string_view>

namespace vservo {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);  // throws std::runtime_error
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view bytes);  // throws on a short write
  void commit();                       // flush, close, rename into place

  const std::filesystem::path& path() const { return final_; }

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  std::FILE* f_ = nullptr;
};

}  // namespace vservo
