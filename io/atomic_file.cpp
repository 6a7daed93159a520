#include "io/atomic_file.hpp"

#include <unistd.h>

#include <stdexcept>
#include <string>

namespace vservo {

AtomicFile::AtomicFile(std::filesystem::path final_path) : final_(std::move(final_path)) {
  temp_ = final_;
  temp_ += ".tmp." + std::to_string(::getpid());
  if (final_.has_parent_path()) std::filesystem::create_directories(final_.parent_path());
  f_ = std::fopen(temp_.c_str(), "wb");
  if (!f_) throw std::runtime_error(final_.string() + ": cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (f_) {
    std::fclose(f_);
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size())
    throw std::runtime_error(final_.string() + ": write failed");
}

void AtomicFile::commit() {
  const bool ok = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  std::fclose(f_);
  f_ = nullptr;
  if (!ok) {
    std::filesystem::remove(temp_);
    throw std::runtime_error(final_.string() + ": write failed");
  }
  std::filesystem::rename(temp_, final_);
}

}  // namespace vservo
