#pragma once
// Files that appear whole or not at all.
//
// Content is written to a temporary name beside the target and renamed over it
// once complete and flushed, so an interrupted run never leaves a half-written
// result behind. Growing files (a history written row by row) keep a `.part`
// suffix until `commit()`.

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace cemdem {

// Writes `path` atomically with what `fill` puts into the stream.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& fill);

class GrowingFile {
public:
  explicit GrowingFile(std::filesystem::path path);
  // Continues the file of an interrupted run: its .part (or the final file,
  // when that run had finished), cut to its first `keep` bytes, is appended to.
  GrowingFile(std::filesystem::path path, std::uintmax_t keep);
  ~GrowingFile();
  GrowingFile(const GrowingFile&) = delete;
  GrowingFile& operator=(const GrowingFile&) = delete;

  std::ostream& stream() { return out_; }
  // Bytes written so far (flushes).
  std::uintmax_t bytes();
  // Flushes and gives the file its final name.
  void commit();

private:
  std::filesystem::path path_, part_;
  std::ofstream out_;
  bool committed_ = false;
};

} // namespace cemdem
