#include "io/output_files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"

namespace sphlub {

std::string temporary_name(const std::string& path) {
  return fmt::format("{}.tmp{}", path, static_cast<long>(::getpid()));
}

void write_file_atomic(const std::string& path, std::string_view text) {
  const std::string tmp = temporary_name(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f)
    throw InputError(
        path, "",
        fmt::format("cannot open the output file for writing ({})", std::strerror(errno)));
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  move_into_place(tmp, path, !wrote || !closed);
}

void move_into_place(const std::string& tmp, const std::string& path, bool write_failed) {
  if (write_failed) {
    std::remove(tmp.c_str());
    throw InputError(path, "", "error while writing the output file (disk full or I/O error?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw InputError(
        path, "",
        fmt::format("cannot move the finished output file into place ({})", std::strerror(err)));
  }
}

OutputFolderLock::OutputFolderLock(const std::string& folder, const std::string& option) {
  namespace fs = std::filesystem;
  if (folder.empty())
    throw InputError("(command line)", option, "is empty: give the name of an output folder");
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError(folder, option, "cannot create the output folder: " + ec.message());
  if (!fs::is_directory(folder, ec)) throw InputError(folder, option, "exists and is not a folder");
  const std::string path = (fs::path(folder) / kFileName).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(
        folder, option,
        fmt::format("cannot create the lock file {} ({})", kFileName, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof(buf) - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      const std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "unknown";
      throw InputError(folder, option,
                       fmt::format("the folder is in use by another sphlub run (pid {}): two runs "
                                   "into one folder would overwrite each other's outputs; give "
                                   "another --out, or wait for that run to end",
                                   pid.substr(0, pid.find_first_of("\n "))));
    }
    throw InputError(folder, option,
                     fmt::format("cannot lock the output folder ({})", std::strerror(err)));
  }
  const std::string me = fmt::format("{}\n", static_cast<long>(::getpid()));
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    // the lock itself holds; only the pid note for a refused second run is missing
  }
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace sphlub
