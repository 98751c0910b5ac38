#include "cgc/core/replace_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

namespace cgc {

namespace {
// All of bytes to fd, resuming after a signal or a short write.
bool write_all(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

bool give_up(const std::string& tmp) {
  const int why = errno;
  ::unlink(tmp.c_str());
  errno = why;
  return false;
}
}  // namespace

std::string replacement_of(const std::string& path) { return path + ".tmp"; }

bool finish_replacing(const std::string& path) {
  const std::string tmp = replacement_of(path);
  // fsync: without it a crash of the machine (not of the run) could rename an empty file in.
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return give_up(tmp);
  const bool synced = ::fsync(fd) == 0;
  if (::close(fd) != 0 || !synced) return give_up(tmp);
  return std::rename(tmp.c_str(), path.c_str()) == 0 || give_up(tmp);
}

bool replace_file(const std::string& path, const std::string& bytes) {
  const std::string tmp = replacement_of(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  const bool written = write_all(fd, bytes);
  if (::close(fd) != 0 || !written) return give_up(tmp);
  return finish_replacing(path);
}

}  // namespace cgc
