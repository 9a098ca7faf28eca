#include "dem/atomic_file.h"

#include "dem/error.h"

#include <unistd.h>

namespace cemdem {

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& fill) {
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw Error("cannot write " + tmp.string());
    fill(out);
    out.flush();
    if (!out)
      throw Error("error while writing " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw Error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

GrowingFile::GrowingFile(std::filesystem::path path) : path_(std::move(path)) {
  part_ = path_;
  part_ += ".part";
  out_.open(part_, std::ios::binary | std::ios::trunc);
  if (!out_)
    throw Error("cannot write " + part_.string());
}

GrowingFile::GrowingFile(std::filesystem::path path, std::uintmax_t keep)
    : path_(std::move(path)) {
  part_ = path_;
  part_ += ".part";
  std::error_code ec;
  if (!std::filesystem::exists(part_) && std::filesystem::exists(path_))
    std::filesystem::rename(path_, part_, ec);
  if (ec || !std::filesystem::exists(part_))
    throw Error("cannot continue " + path_.string() + ": neither it nor its .part exists");
  if (std::filesystem::file_size(part_) < keep)
    throw Error("cannot continue " + part_.string() + ": it is shorter (" +
                std::to_string(std::filesystem::file_size(part_)) +
                " bytes) than when the checkpoint was written (" + std::to_string(keep) +
                " bytes)");
  std::filesystem::resize_file(part_, keep, ec);
  if (ec)
    throw Error("cannot cut " + part_.string() + ": " + ec.message());
  out_.open(part_, std::ios::binary | std::ios::app);
  if (!out_)
    throw Error("cannot write " + part_.string());
}

std::uintmax_t GrowingFile::bytes() {
  if (committed_)
    return std::filesystem::file_size(path_);
  out_.flush();
  if (!out_)
    throw Error("error while writing " + part_.string());
  return std::filesystem::file_size(part_);
}

GrowingFile::~GrowingFile() {
  // An uncommitted file keeps its .part name: visibly incomplete.
  if (out_.is_open())
    out_.close();
}

void GrowingFile::commit() {
  if (committed_)
    return;
  out_.flush();
  if (!out_)
    throw Error("error while writing " + part_.string());
  out_.close();
  std::filesystem::rename(part_, path_);
  committed_ = true;
}

} // namespace cemdem
