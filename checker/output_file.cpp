#include "checker/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sortcheck::checker {

namespace fs = std::filesystem;

fs::path directory_of(const fs::path& file) {
  return file.has_parent_path() ? file.parent_path() : fs::path(".");
}

fs::path output_target(const fs::path& path) {
  fs::path p = path;
  for (int hops = 0; hops < 40; ++hops) {  // Linux's own limit on links followed.
    std::error_code ec;
    if (!fs::is_symlink(p, ec)) return p;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) return p;  // The open that follows says why.
    p = link.is_absolute() ? link : (directory_of(p) / link).lexically_normal();
  }
  throw OutputError(path.string(), std::strerror(ELOOP));
}

bool written_in_place(const fs::path& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

OutputFile::OutputFile(fs::path path) : path_(std::move(path)), target_(output_target(path_)) {
  struct stat old {};
  const bool exists = ::stat(target_.c_str(), &old) == 0;
  if (exists && S_ISDIR(old.st_mode)) throw OutputError(path_.string(), "is a directory");
  if (exists && !S_ISREG(old.st_mode)) {  // A device, FIFO or socket: written in place.
    fd_ = ::open(target_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd_ < 0) throw OutputError(path_.string(), std::strerror(errno));
    return;
  }
  std::string name = target_.filename().string();
  name.insert(0, 1, '.');
  name.append(".XXXXXX");  // Not "." + name + "...": GCC 12 warns of a false overlap there.
  temp_ = (directory_of(target_) / name).string();
  fd_ = ::mkstemp(temp_.data());
  if (fd_ < 0) {
    const int error = errno;
    temp_.clear();
    throw OutputError(path_.string(), std::strerror(error));
  }
  // A new file gets the usual 0644; one written over keeps its mode.
  if (::fchmod(fd_, exists ? old.st_mode & 07777 : 0644) != 0) fail(errno);
}

OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!temp_.empty()) ::unlink(temp_.c_str());
}

void OutputFile::fail(int error) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  throw OutputError(path_.string(), std::strerror(error));
}

void OutputFile::write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) throw OutputError(path_.string(), "already closed");
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(errno);
    if (n == 0) fail(EIO);
    done += static_cast<std::size_t>(n);
  }
}

void OutputFile::commit() {
  if (fd_ < 0) throw OutputError(path_.string(), "already closed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail(errno);
  if (temp_.empty()) return;
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
  temp_.clear();
}

}  // namespace sortcheck::checker
