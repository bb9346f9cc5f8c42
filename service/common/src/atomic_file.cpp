#include "sov/common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace sov {

AtomicTextFile::AtomicTextFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(target_.string() + ".partial." + std::to_string(::getpid())) {}

AtomicTextFile::~AtomicTextFile() {
  if (!committed_) {
    if (out_.is_open()) out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

Status AtomicTextFile::open() {
  if (target_.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(target_.parent_path(), ec);
    if (ec) return make_error(ErrorCode::kIo, target_.parent_path().string() + ": " + ec.message());
  }
  out_.open(temp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) return make_error(ErrorCode::kIo, temp_.string() + ": cannot open for writing");
  return {};
}

Status AtomicTextFile::commit() {
  out_.flush();
  if (!out_) return make_error(ErrorCode::kIo, temp_.string() + ": write failed");
  out_.close();
  // fsync the data before the rename so that a power cut leaves either the old or the new file.
  int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    (void)::fsync(fd);
    ::close(fd);
  }
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) return make_error(ErrorCode::kIo, target_.string() + ": " + ec.message());
  committed_ = true;
  return {};
}

Status write_file_atomically(const std::filesystem::path& target, const std::string& contents) {
  AtomicTextFile file(target);
  if (auto s = file.open(); !s) return s;
  file.stream() << contents;
  return file.commit();
}

}  // namespace sov
