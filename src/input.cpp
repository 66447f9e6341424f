// input.cpp — capped reading of input files (see ftforce/input.hpp).
#include "ftforce/input.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>

namespace ftforce {
namespace {

std::string size_text(std::size_t bytes) {
  if (bytes % (1024 * 1024) == 0) return std::to_string(bytes / (1024 * 1024)) + " MiB";
  if (bytes % 1024 == 0) return std::to_string(bytes / 1024) + " KiB";
  return std::to_string(bytes) + " bytes";
}

[[noreturn]] void too_large(std::size_t cap) {
  throw InputError("is larger than the input limit of " + size_text(cap) +
                   " (set FTFORCE_MAX_INPUT_BYTES to change it)");
}

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::size_t max_input_bytes() {
  const char* text = std::getenv("FTFORCE_MAX_INPUT_BYTES");
  if (text == nullptr) return kDefaultMaxInputBytes;
  const char* end = text + std::strlen(text);
  unsigned long long value = 0;
  const auto [ptr, ec] = std::from_chars(text, end, value);
  if (ec != std::errc() || ptr != end || ptr == text || value == 0) {
    std::string shown(text, std::min<std::size_t>(std::strlen(text), 40));
    throw std::invalid_argument("FTFORCE_MAX_INPUT_BYTES: '" + shown +
                                "' is not a positive whole number of bytes");
  }
  return static_cast<std::size_t>(value);
}

std::string read_input_file(const std::string& path) {
  const std::size_t cap = max_input_bytes();
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) throw InputError(std::strerror(errno));
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) throw InputError(std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw InputError("is a directory");
  if (S_ISREG(info.st_mode) && static_cast<unsigned long long>(info.st_size) > cap) too_large(cap);
  std::string text;
  char buffer[65536];
  while (true) {
    const ssize_t got = ::read(fd.get(), buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(std::string("read error: ") + std::strerror(errno));
    }
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > cap) too_large(cap);
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

}  // namespace ftforce
