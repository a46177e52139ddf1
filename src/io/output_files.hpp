// Output files that a reader never sees half-written, and output folders that one run owns.
//
// write_file_atomic writes to a temporary name beside the target and renames it over the target
// when complete (rename is atomic on one file system), so a crash, a full disk or a second
// writer leaves either the old file or the new one, never a mixture.
//
// OutputFolderLock holds an exclusive advisory lock (flock) on <folder>/.sphlub.lock for its
// lifetime; the file records the holder's pid. A second run into the same folder is refused
// with a message naming the folder and that pid. The lock goes with the process (also on
// SIGKILL), so a stale lock file never blocks a later run.
#pragma once
#include <string>
#include <string_view>

namespace sphlub {

// Throws InputError(path, "", ...) when the file cannot be written.
void write_file_atomic(const std::string& path, std::string_view text);

// The temporary name write_file_atomic uses for `path` (same folder, so rename stays atomic).
std::string temporary_name(const std::string& path);
// Renames the finished temporary `tmp` over `path`; when `write_failed` (or the rename fails)
// removes it and throws InputError(path, ...).
void move_into_place(const std::string& tmp, const std::string& path, bool write_failed);

class OutputFolderLock {
 public:
  // Creates the folder if needed and takes its lock; throws InputError(folder, option, ...)
  // when another process holds it or the folder cannot be created.
  OutputFolderLock(const std::string& folder, const std::string& option = "--out");
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;
  static constexpr const char* kFileName = ".sphlub.lock";

 private:
  int fd_ = -1;
};

}  // namespace sphlub
