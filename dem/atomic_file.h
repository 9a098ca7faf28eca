#pragma once
// Files that appear whole or not at all, and that say why when they cannot.
//
// Content is written to a temporary name beside the target and renamed over it
// once complete, so an interrupted run never leaves a half-written result
// behind. Growing files (a history written row by row) keep a `.part`
// suffix until `commit()`. Every write goes through write(2), so a failure is
// a WriteError naming the file and errno's reason (a full disk, a file-size
// limit, an I/O error); a temporary that failed is removed.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

namespace cemdem {

// Writes `path` atomically with what `fill` puts into the stream. With
// `durable`, the file and its directory are synced (fsync) before and after
// the rename, so that the new version survives a power loss too.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& fill, bool durable = false);

// Writes `n` bytes to the file descriptor `fd` (retrying short writes);
// throws WriteError naming `file`.
void write_all(int fd, const void* data, std::size_t n, const std::filesystem::path& file);
// fsync of a directory, so that a rename into it is durable. Throws WriteError.
void sync_directory(const std::filesystem::path& dir);

class GrowingFile {
public:
  explicit GrowingFile(std::filesystem::path path);
  // Continues the file of an interrupted run: its .part (or the final file,
  // when that run had finished), cut to its first `keep` bytes, is appended to.
  GrowingFile(std::filesystem::path path, std::uintmax_t keep);
  ~GrowingFile();
  GrowingFile(const GrowingFile&) = delete;
  GrowingFile& operator=(const GrowingFile&) = delete;

  // What is put here reaches the file at flush(), bytes() or commit().
  std::ostream& stream() { return buffer_; }
  // Writes what the stream holds. Throws WriteError.
  void flush();
  // Bytes written so far (flushes).
  std::uintmax_t bytes();
  // Flushes and gives the file its final name.
  void commit();

private:
  void open(int flags);

  std::filesystem::path path_, part_;
  std::ostringstream buffer_;
  int fd_ = -1;
  std::uintmax_t size_ = 0;
  bool committed_ = false;
};

} // namespace cemdem
