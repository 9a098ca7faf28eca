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
