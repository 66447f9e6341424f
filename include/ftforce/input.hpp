// ftforce/input.hpp — how ftforce reads its input files (scenarios, URDF): whole, with a
// size cap, so that /dev/zero, /dev/urandom or a runaway pipe cannot grow memory without
// bound. Regular files, FIFOs, pipes and character devices are all read under the cap.
// Room: I/O layer (setup); may allocate and throw.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace ftforce {

/// The default cap on one input file: 16 MiB (the largest published URDF is ~100 KB).
inline constexpr std::size_t kDefaultMaxInputBytes = std::size_t{16} * 1024 * 1024;

/// The cap in force: the environment variable FTFORCE_MAX_INPUT_BYTES when set (a positive
/// whole number of bytes), else kDefaultMaxInputBytes. Throws std::invalid_argument naming
/// the variable when it is set to anything else.
[[nodiscard]] std::size_t max_input_bytes();

/// An input file that cannot be read. what() is the problem alone, without the path
/// (e.g. "is a directory", "No such file or directory", "is larger than the input limit of
/// 16 MiB (FTFORCE_MAX_INPUT_BYTES)"); the loaders put the path and context in front.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole content of the file at `path`, at most max_input_bytes() bytes. Throws
/// InputError for a folder, a file that cannot be opened or read, or one larger than the cap
/// (a regular file's size is checked before reading; anything else is read up to the cap).
[[nodiscard]] std::string read_input_file(const std::string& path);

}  // namespace ftforce
