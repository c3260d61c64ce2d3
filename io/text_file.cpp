#include "io/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace corridor {

namespace {

[[noreturn]] void refuseNonRegular(const std::string& path, const std::string& what, mode_t mode) {
  throw std::runtime_error(path + ": " + what + " is " +
                           (S_ISDIR(mode) ? "a directory" : "not a regular file (a FIFO, socket or device)"));
}

}  // namespace

std::string readTextFile(const std::string& path, const std::string& what, size_t maxBytes) {
  // Checked before opening (opening a device can have effects of its own), and again on the opened
  // descriptor in case the name was replaced in between.
  struct stat before {};
  if (::stat(path.c_str(), &before) == 0 && !S_ISREG(before.st_mode))
    refuseNonRegular(path, what, before.st_mode);
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw std::runtime_error(path + ": cannot open " + what + " (" +
                             (err == ENOENT ? std::string("no such file") : std::strerror(err)) + ")");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    refuseNonRegular(path, what, st.st_mode);
  }
  if (uint64_t(st.st_size) > maxBytes) {
    ::close(fd);
    throw std::runtime_error(path + ": " + what + " over " + std::to_string(maxBytes >> 20) + " MiB");
  }
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(path + ": cannot read " + what + " (" + std::strerror(err) + ")");
    }
    if (got == 0) break;
    text.append(buffer, size_t(got));
    if (text.size() > maxBytes) {
      ::close(fd);
      throw std::runtime_error(path + ": " + what + " over " + std::to_string(maxBytes >> 20) + " MiB");
    }
  }
  ::close(fd);
  return text;
}

}  // namespace corridor
