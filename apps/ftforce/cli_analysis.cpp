// apps/ftforce/cli_analysis.cpp — see cli_analysis.hpp.
#include "cli_analysis.hpp"

#include "cli_common.hpp"

#include "ftforce/analysis.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <system_error>

namespace ftforce::cli {

report::Report run_scenario(const Scenario& scenario, bool strict) {
  report::Report result = analysis::run(scenario);
  if (result.status == Status::InvalidInput && !scenario.largest.key.empty()) {
    throw ScenarioError(scenario.source, scenario.largest.line, scenario.largest.key,
                        scenario.largest.text +
                            " is so large that the forces or torques computed from it overflow a double (it is "
                            "the largest number in the file; scale the problem down)");
  }
  if ((strict || scenario.unreachable_is_error) && result.force_unreachable) {
    const std::string problem = report::unreachable_force_problem(result);
    throw ScenarioError(scenario.source, scenario.manipulator_force_line, "manipulator.force",
                        problem.substr(problem.find(": ") + 2) + (strict ? " (--strict)" : " (on_unreachable: error)"));
  }
  return result;
}

int report_failures(const report::Report& report) {
  if (!analysis::any_failed(report)) return kExitOk;
  const std::string prefix = report.source.empty() ? std::string{} : report.source + ": ";
  if (report.status < Status::Ok) {
    std::cerr << "ftforce: " << one_line(prefix + report.message) << "\n";
    return kExitFailed;
  }
  int shown = 0, failed = 0;
  for (const report::FaultReport& f : report.faults) {
    for (std::size_t k = 0; k < f.results.size(); ++k) {
      if (f.results[k].status >= Status::Ok) continue;
      ++failed;
      if (shown < 3 && k < f.messages.size()) {
        std::cerr << "ftforce: " << one_line(prefix + f.messages[k]) << "\n";
        ++shown;
      }
    }
  }
  if (failed > shown) std::cerr << "ftforce: ... " << failed - shown << " more answers failed\n";
  return kExitFailed;
}

namespace {
[[noreturn]] void fail_write(const std::string& path, const std::string& what, int error) {
  throw std::runtime_error("cannot write '" + path + "': " + what + ": " + std::strerror(error));
}
}  // namespace

StreamOutput::StreamOutput(std::string path) : path_(std::move(path)) {
  if (path_.empty()) return;
  const std::filesystem::path target(path_);
  std::error_code ec;
  if (!target.has_filename() || std::filesystem::is_directory(target, ec)) {
    throw std::runtime_error("cannot write '" + path_ + "': it is a directory, not a file name");
  }
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    temporary_ = (folder / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                            std::to_string(attempt)))
                     .string();
    fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt >= 100)) fail_write(path_, "cannot create a temporary file", errno);
  }
  file_ = ::fdopen(fd, "w");
  if (file_ == nullptr) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary_.c_str());
    fail_write(path_, "cannot open the temporary file", error);
  }
}

StreamOutput::~StreamOutput() { abandon(); }

void StreamOutput::write(const std::string& text) {
  if (file_ == nullptr && path_.empty()) {
    std::cout << text;
    if (!std::cout) throw std::runtime_error("cannot write to standard output");
    return;
  }
  if (file_ == nullptr) throw std::runtime_error("cannot write '" + path_ + "': the output is closed");
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) fail_write(path_, "write failed", errno);
}

void StreamOutput::commit() {
  if (path_.empty()) {
    std::cout << std::flush;
    if (!std::cout) throw std::runtime_error("cannot write to standard output");
    committed_ = true;
    return;
  }
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int error = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) {
    ::unlink(temporary_.c_str());
    fail_write(path_, "flush failed", flushed ? errno : error);
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(temporary_.c_str());
    fail_write(path_, "rename failed", rename_error);
  }
  committed_ = true;
}

void StreamOutput::abandon() noexcept {
  if (committed_ || path_.empty()) return;
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!temporary_.empty()) {
    ::unlink(temporary_.c_str());
    temporary_.clear();
  }
}

}  // namespace ftforce::cli
