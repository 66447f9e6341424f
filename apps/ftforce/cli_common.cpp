// apps/ftforce/cli_common.cpp — see cli_common.hpp.
#include "cli_common.hpp"

#include "ftforce/number.hpp"
#include "ftforce/urdf.hpp"

#include "ftforce/robots.hpp"
#include "ftforce/threads.hpp"

#include "signals.hpp"
#include "text.hpp"  // src/: the library's quoting of echoed values

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <system_error>

namespace ftforce::cli {

// --- CommandRunner ----------------------------------------------------------------------------

void CommandRunner::add(const CLI::App* subcommand, CommandFn action) {
  commands_.emplace_back(subcommand, std::move(action));
}

int CommandRunner::run(const CLI::App& app) const {
  for (const CLI::App* selected : app.get_subcommands()) {
    for (const auto& [subcommand, action] : commands_) {
      if (subcommand == selected) return action();
    }
  }
  throw UsageError("no subcommand given (see ftforce --help)");
}

// --- the robot -----------------------------------------------------------------------------------

void add_robot_options(CLI::App& sub, RobotSource& source) {
  std::string names;
  for (const std::string& name : robots::names()) names += (names.empty() ? "" : ", ") + name;
  CLI::Option* robot = sub.add_option("--robot", source.robot, "Built-in robot: " + names)->type_name("NAME");
  CLI::Option* urdf = sub.add_option("--urdf", source.urdf, "URDF file: a path, or the name of a bundled file (ftforce robots), in place of --robot")->type_name("PATH");
  CLI::Option* base = sub.add_option("--base", source.base_link, "URDF base link (default: the root)")->type_name("LINK");
  CLI::Option* tip = sub.add_option("--tip", source.tip_link, "URDF tip link (default: the end of the only chain)")->type_name("LINK");
  robot->excludes(urdf);
  base->needs(urdf);
  tip->needs(urdf);
}

Chain resolve_robot(const RobotSource& source) {
  if (!source.urdf.empty()) {
    // A path (relative to the working folder), else a bundled file name, whose entry
    // brings the arm's base and tip where the options give none. The loader's message
    // names the file and the problem; warnings go to stderr.
    urdf::LoadReport loaded = urdf::load_named(source.urdf, {source.base_link, source.tip_link});
    for (const std::string& warning : loaded.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    return std::move(loaded.chain);
  }
  if (source.robot.empty()) throw UsageError("give the robot: --robot NAME or --urdf PATH");
  try {
    return robots::by_name(source.robot);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--robot: ") + e.what());
  }
}

// --- joint values ----------------------------------------------------------------------------------

std::string echo(const std::string& text) { return detail::in_quotes(text); }

namespace {
std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}
}  // namespace

Eigen::VectorXd parse_joint_values(const std::string& text, const Chain& chain, bool degrees,
                                   const std::string& option) {
  const std::string joints = "robot " + echo(chain.name()) + " has " + std::to_string(chain.dof()) +
                             (chain.dof() == 1 ? " joint" : " joints");
  if (trim(text).empty()) throw UsageError(option + " is empty; " + joints);
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string token =
        trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    const std::string where = option + " value " + std::to_string(values.size() + 1);
    if (token.empty()) throw UsageError(where + " is empty (in " + echo(text) + ")");
    // The same reader as the scenario files' (ftforce/number.hpp).
    const NumberText read = read_number(token);
    if (!read.ok) throw UsageError(where + " " + echo(token) + " " + read.problem);
    const double value = read.value;
    if (!std::isfinite(value)) throw UsageError(where + " " + echo(token) + " is not a finite number");
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (static_cast<int>(values.size()) != chain.dof()) {
    throw UsageError(option + " has " + std::to_string(values.size()) + (values.size() == 1 ? " value; " : " values; ") +
                     joints);
  }
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const bool convert = degrees && chain.joint(i).type == JointType::Revolute;
    q[i] = convert ? values[static_cast<std::size_t>(i)] * (std::numbers::pi / 180.0) : values[static_cast<std::size_t>(i)];
  }
  return q;
}

// --- formats and frames ------------------------------------------------------------------------------

CLI::Validator one_of(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return CLI::Validator(
      [names, list](std::string& value) {
        for (const std::string& n : names) {
          if (value == n) return std::string();
        }
        return echo(value) + " is not one of: " + list;
      },
      "");
}

long long parse_whole_number(const std::string& text, const std::string& option, long long lo, long long hi) {
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || value < lo || value > hi) {
    const std::string range = hi == std::numeric_limits<long long>::max()
                                  ? ">= " + std::to_string(lo)
                                  : "in " + std::to_string(lo) + ".." + std::to_string(hi);
    throw UsageError(option + " " + echo(text) + " is not a whole number " + range);
  }
  return value;
}

int parse_threads(const std::string& text) {
  const long long threads = parse_whole_number(text, "--threads", 1, std::numeric_limits<long long>::max());
  try {
    return static_cast<int>(check_threads(threads, "--threads"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void add_format_option(CLI::App& sub, std::string& format) {
  sub.add_option("--format", format, "Output format")
      ->check(one_of({"table", "json"}))
      ->type_name("table|json")
      ->capture_default_str();
}

Format parse_format(const std::string& text) {
  if (text == "table") return Format::Table;
  if (text == "json") return Format::Json;
  throw UsageError("--format " + echo(text) + " is not one of: table, json");
}

void add_frame_option(CLI::App& sub, std::string& frame) {
  sub.add_option("--frame", frame, "Frame of the Jacobian: base (world) or tool (end effector)")
      ->check(one_of({"base", "tool"}))
      ->type_name("base|tool")
      ->capture_default_str();
}

Frame parse_frame(const std::string& text) {
  if (text == "base") return Frame::Base;
  if (text == "tool") return Frame::Tool;
  throw UsageError("--frame " + echo(text) + " is not one of: base, tool");
}

void add_format_option(CLI::App& sub, std::string& format, const std::vector<std::string>& formats) {
  std::string names;
  for (const std::string& f : formats) names += (names.empty() ? "" : "|") + f;
  sub.add_option("--format", format, "Output format")
      ->check(one_of(formats))
      ->type_name(names)
      ->capture_default_str();
}

void add_output_option(CLI::App& sub, std::string& path) {
  // An empty --output '' would otherwise mean standard output without saying so.
  const CLI::Validator not_empty(
      [](std::string& value) {
        return value.empty() ? std::string("the path is empty (give a file name, or - for standard output)")
                             : std::string();
      },
      "PATH");
  sub.add_option("--output", path,
                 "Write the output to this file instead of standard output (- for standard output); a regular "
                 "file is replaced atomically, a device or FIFO written as it is")
      ->type_name("PATH")
      ->check(not_empty);
}

// --- output ------------------------------------------------------------------------------------------

namespace {
[[noreturn]] void fail_write(const std::string& path, const std::string& what, int error) {
  throw std::runtime_error("cannot write " + echo(path) + ": " + what + ": " + std::strerror(error));
}
}  // namespace

namespace {
// Writes all of `text` to `fd`; false with errno set on the first failure. A write that a
// signal interrupted in a cooperative phase (a FIFO whose reader stopped reading) ends it.
bool write_all(int fd, const std::string& text) {
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR && signals::received() != 0) throw signals::Interrupted(signals::received());
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  return true;
}

// Where a symlink chain ends (the link's target, which need not exist yet): the file to
// replace, so that the link stays a link. Relative targets are relative to the link's folder.
std::filesystem::path final_target(const std::string& path) {
  std::filesystem::path current(path);
  for (int hop = 0; hop < 40; ++hop) {
    struct stat info {};
    if (::lstat(current.c_str(), &info) != 0 || !S_ISLNK(info.st_mode)) return current;
    std::error_code ec;
    const std::filesystem::path next = std::filesystem::read_symlink(current, ec);
    if (ec) fail_write(path, "cannot read the symbolic link", ec.value());
    current = next.is_absolute() ? next : current.parent_path() / next;
  }
  fail_write(path, "cannot follow the symbolic link", ELOOP);
}
}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_.empty() || path_ == "-") return;  // standard output
  // What the path names, following symbolic links: anything but a regular file (or a new
  // name) is written in place; the temporary-and-rename dance would replace a device.
  struct stat info {};
  const bool exists = ::stat(path_.c_str(), &info) == 0;
  if (exists && S_ISDIR(info.st_mode)) {
    throw std::runtime_error("cannot write '" + path_ + "': it is a directory, not a file name");
  }
  if (exists && !S_ISREG(info.st_mode)) {
    signals::output_in_place();
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY | (S_ISFIFO(info.st_mode) ? O_NONBLOCK : 0));
    if (fd_ < 0 && errno == ENXIO && S_ISFIFO(info.st_mode)) {
      // A FIFO nobody reads yet: opening it waits for a reader, so say what we wait for
      // (Ctrl-C still ends the wait: the signal handler exits).
      std::cerr << "ftforce: waiting for a reader of the FIFO " << echo(path_) << std::endl;
      fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    }
    if (fd_ < 0) fail_write(path_, "cannot open", errno);
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags >= 0 && (flags & O_NONBLOCK) != 0) (void)::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK);
    return;
  }
  target_ = final_target(path_).string();
  const std::filesystem::path target(target_);
  if (!target.has_filename()) {
    throw std::runtime_error("cannot write '" + path_ + "': it is a directory, not a file name");
  }
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  // A name of our own in the same folder (rename is atomic only within one file system).
  // O_EXCL makes it ours; mode 0666 lets the umask decide the permissions of a new file.
  for (int attempt = 0; fd_ < 0; ++attempt) {
    temporary_ = (folder / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                            std::to_string(attempt)))
                     .string();
    {
      // Created and registered with the signals blocked: a signal handler removes it.
      const signals::Blocked blocked;
      fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ >= 0) signals::set_temporary(temporary_);
    }
    if (fd_ < 0 && (errno != EEXIST || attempt >= 100)) {
      const int error = errno;
      temporary_.clear();
      fail_write(path_, "cannot create a temporary file", error);
    }
  }
  // An existing file keeps its permissions, and its owner and group where the process may
  // set them (root, or the owner itself).
  if (exists) {
    if (::fchmod(fd_, info.st_mode & 07777) != 0) give_up("cannot keep the file's mode", errno);
    if (::fchown(fd_, info.st_uid, info.st_gid) != 0 && errno != EPERM) give_up("cannot keep the file's owner", errno);
  }
}

OutputFile::~OutputFile() { abandon(); }

void OutputFile::give_up(const char* what, int error) {
  abandon();
  fail_write(path_, what, error);
}

void OutputFile::write(const std::string& text) {
  if (committed_) throw std::runtime_error("cannot write '" + path_ + "': the output is closed");
  if (fd_ < 0) {
    std::cout << text;
    if (!std::cout) throw std::runtime_error("cannot write to standard output");
    return;
  }
  if (!write_all(fd_, text)) give_up("write failed", errno);
}

void OutputFile::commit() {
  if (fd_ < 0) {
    std::cout << std::flush;
    if (!std::cout) throw std::runtime_error("cannot write to standard output");
    committed_ = true;
    signals::finished();
    return;
  }
  if (temporary_.empty()) {  // a device, a FIFO or a socket: its close reports late errors
    const int fd = fd_;
    fd_ = -1;
    committed_ = true;
    if (::close(fd) != 0) fail_write(path_, "close failed", errno);
    signals::finished();
    return;
  }
  if (::fsync(fd_) != 0) give_up("flush failed", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) give_up("flush failed", errno);
  // The commit point: a signal that came before the rename ends the program without the
  // file; one that comes after it is too late to stop anything (signals::finished).
  const signals::Blocked blocked;
  signals::end_now_if_pending();
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) give_up("rename failed", errno);
  signals::clear_temporary();
  temporary_.clear();
  committed_ = true;
  signals::finished();
}

void OutputFile::abandon() noexcept {
  const signals::Blocked blocked;
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!temporary_.empty()) {
    ::unlink(temporary_.c_str());
    signals::clear_temporary();
    temporary_.clear();
  }
}

void write_output(const std::string& path, const std::string& text) {
  OutputFile out(path);
  out.write(text);
  out.commit();
}

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  std::string text = out.str();
  // "-0.000000" reads as a sign error in a table; a value that rounds to zero is zero.
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

std::string one_line(const std::string& message) {
  std::string line;
  line.reserve(message.size());
  for (const char c : message) line += (c == '\n' || c == '\r') ? ' ' : c;
  while (!line.empty() && line.back() == ' ') line.pop_back();
  // Whatever reached the message raw (a library's text, an echo that forgot to quote) reaches
  // the terminal escaped: an ESC or BEL from a file is never written to it.
  return detail::printable(line);
}

}  // namespace ftforce::cli
