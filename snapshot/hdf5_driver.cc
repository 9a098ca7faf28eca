#include "snapshot/hdf5_driver.h"

#include "base/error.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <map>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace cemdem::hdf5_detail {

namespace {

constexpr haddr_t kPage = 4096;
constexpr std::uint64_t kMagic = 0x63656d64656d696fULL;

thread_local int t_open_errno = 0;
thread_local int t_close_errno = 0;

struct State {
  std::uint64_t magic = kMagic;
  int fd = -1;
  haddr_t eoa = 0, eof = 0;
  dev_t dev{};
  ino_t ino{};
  int error = 0;                                       // errno of the first failure (sticky)
  haddr_t committed = 0;                               // the file's length at the last commit
  haddr_t truncate_to = HADDR_UNDEF;                   // a truncation below `committed`, held
  std::map<haddr_t, std::vector<unsigned char>> pages; // held writes by page number
};

// What HDF5 holds: its H5FD_t first, as the virtual file layer requires.
struct Driver {
  H5FD_t pub;
  State* state;
};

State& state(const H5FD_t* f) {
  return *reinterpret_cast<const Driver*>(f)->state;
}

// Reads [addr, addr + n) of the file itself; zeros beyond its end.
bool read_disk(const State& s, haddr_t addr, std::size_t n, unsigned char* out) {
  while (n > 0) {
    const ssize_t r = ::pread(s.fd, out, n, static_cast<off_t>(addr));
    if (r < 0 && errno == EINTR)
      continue;
    if (r < 0)
      return false;
    if (r == 0) {
      std::memset(out, 0, n);
      return true;
    }
    out += r, addr += static_cast<haddr_t>(r), n -= static_cast<std::size_t>(r);
  }
  return true;
}

bool write_disk(const State& s, haddr_t addr, std::size_t n, const unsigned char* in) {
  while (n > 0) {
    const ssize_t w = ::pwrite(s.fd, in, n, static_cast<off_t>(addr));
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0) {
      if (w == 0)
        errno = ENOSPC;
      return false;
    }
    in += w, addr += static_cast<haddr_t>(w), n -= static_cast<std::size_t>(w);
  }
  return true;
}

// Copies [addr, addr + n) into held pages (made from the file's bytes first).
bool hold(State& s, haddr_t addr, std::size_t n, const unsigned char* in) {
  while (n > 0) {
    const haddr_t page = addr / kPage, lo = addr - page * kPage;
    const std::size_t m = std::min<std::size_t>(n, kPage - lo);
    auto [it, fresh] = s.pages.try_emplace(page);
    if (fresh) {
      it->second.resize(kPage);
      if (!read_disk(s, page * kPage, kPage, it->second.data()))
        return false;
    }
    std::memcpy(it->second.data() + lo, in, m);
    in += m, addr += m, n -= m;
  }
  return true;
}

// Brings held pages that overlap a direct write up to date.
void patch_held(State& s, haddr_t addr, std::size_t n, const unsigned char* in) {
  if (s.pages.empty())
    return;
  for (auto it = s.pages.lower_bound(addr / kPage);
       it != s.pages.end() && it->first * kPage < addr + n; ++it) {
    const haddr_t p0 = it->first * kPage;
    const haddr_t a = std::max(addr, p0), b = std::min<haddr_t>(addr + n, p0 + kPage);
    std::memcpy(it->second.data() + (a - p0), in + (a - addr), b - a);
  }
}

int commit(State& s, bool durable) {
  if (s.error)
    return s.error;
  for (const auto& [page, bytes] : s.pages) {
    const haddr_t p0 = page * kPage;
    const haddr_t end = std::min<haddr_t>(p0 + kPage, s.eof);
    if (end > p0 && !write_disk(s, p0, end - p0, bytes.data()))
      return s.error = errno;
  }
  s.pages.clear();
  if (s.truncate_to != HADDR_UNDEF) {
    if (::ftruncate(s.fd, static_cast<off_t>(s.truncate_to)) != 0)
      return s.error = errno;
    s.truncate_to = HADDR_UNDEF;
  }
  if (durable && ::fsync(s.fd) != 0)
    return s.error = errno;
  s.committed = s.eof;
  return 0;
}

H5FD_t* open_file(const char* name, unsigned flags, hid_t, haddr_t) {
  int o = O_CLOEXEC | ((flags & H5F_ACC_RDWR) ? O_RDWR : O_RDONLY);
  if (flags & H5F_ACC_TRUNC)
    o |= O_TRUNC;
  if (flags & H5F_ACC_CREAT)
    o |= O_CREAT;
  if (flags & H5F_ACC_EXCL)
    o |= O_EXCL;
  t_open_errno = 0;
  const int fd = ::open(name, o, 0644);
  struct stat sb {};
  if (fd < 0 || ::fstat(fd, &sb) != 0) {
    t_open_errno = errno;
    if (fd >= 0)
      ::close(fd);
    return nullptr;
  }
  auto* d = new Driver{};
  d->state = new State;
  State& s = *d->state;
  s.fd = fd;
  s.dev = sb.st_dev;
  s.ino = sb.st_ino;
  s.eof = s.committed = static_cast<haddr_t>(sb.st_size);
  return &d->pub;
}

herr_t close_file(H5FD_t* f) {
  auto* d = reinterpret_cast<Driver*>(f);
  State& s = *d->state;
  t_close_errno = 0;
  if (!s.error)
    commit(s, false);
  if (s.error) {
    // The last commit's file, without the tail written after it.
    s.pages.clear();
    if (::ftruncate(s.fd, static_cast<off_t>(s.committed)) != 0) {
      // Nothing more to do: the tail stays, unreferenced.
    }
  }
  if (::close(s.fd) != 0 && !s.error)
    s.error = errno;
  t_close_errno = s.error;
  delete d->state;
  delete d;
  return 0;
}

int compare(const H5FD_t* a, const H5FD_t* b) {
  const State &x = state(a), &y = state(b);
  if (x.dev != y.dev)
    return x.dev < y.dev ? -1 : 1;
  if (x.ino != y.ino)
    return x.ino < y.ino ? -1 : 1;
  return 0;
}

herr_t query(const H5FD_t*, unsigned long* flags) {
  if (flags)
    *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
             H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_DEFAULT_VFD_COMPATIBLE;
  return 0;
}

haddr_t get_eoa(const H5FD_t* f, H5FD_mem_t) {
  return state(f).eoa;
}
herr_t set_eoa(H5FD_t* f, H5FD_mem_t, haddr_t addr) {
  state(f).eoa = addr;
  return 0;
}
haddr_t get_eof(const H5FD_t* f, H5FD_mem_t) {
  return state(f).eof;
}
herr_t get_handle(H5FD_t* f, hid_t, void** handle) {
  *handle = &state(f);
  return 0;
}

herr_t read(H5FD_t* f, H5FD_mem_t, hid_t, haddr_t addr, size_t size, void* buffer) {
  State& s = state(f);
  auto* out = static_cast<unsigned char*>(buffer);
  if (s.pages.empty())
    return read_disk(s, addr, size, out) ? 0 : -1;
  while (size > 0) {
    const haddr_t page = addr / kPage, lo = addr - page * kPage;
    const std::size_t m = std::min<std::size_t>(size, kPage - lo);
    const auto it = s.pages.find(page);
    if (it != s.pages.end())
      std::memcpy(out, it->second.data() + lo, m);
    else if (!read_disk(s, addr, m, out))
      return -1;
    out += m, addr += m, size -= m;
  }
  return 0;
}

herr_t write(H5FD_t* f, H5FD_mem_t, hid_t, haddr_t addr, size_t size, const void* buffer) {
  State& s = state(f);
  const auto* in = static_cast<const unsigned char*>(buffer);
  const haddr_t end = addr + size;
  if (s.error) {
    if (!hold(s, addr, size, in))
      return -1;
  } else {
    if (addr < s.committed) {
      const std::size_t m = std::min<std::size_t>(size, s.committed - addr);
      if (!hold(s, addr, m, in))
        return -1;
      in += m, addr += m, size -= m;
    }
    if (size > 0) {
      patch_held(s, addr, size, in);
      if (!write_disk(s, addr, size, in)) {
        s.error = errno;
        if (!hold(s, addr, size, in))
          return -1;
      }
    }
  }
  s.eof = std::max(s.eof, end);
  return 0;
}

herr_t truncate(H5FD_t* f, hid_t, hbool_t) {
  State& s = state(f);
  if (s.eoa == s.eof)
    return 0;
  if (s.error || s.eoa < s.committed)
    s.truncate_to = s.eoa; // applied by the commit (never, after a failure)
  else if (::ftruncate(s.fd, static_cast<off_t>(s.eoa)) != 0)
    s.error = errno;
  s.eof = s.eoa;
  // Held bytes beyond the new end are gone.
  for (auto it = s.pages.lower_bound(s.eof / kPage); it != s.pages.end();) {
    const haddr_t p0 = it->first * kPage;
    if (p0 >= s.eof) {
      it = s.pages.erase(it);
    } else {
      std::fill(it->second.begin() + static_cast<std::ptrdiff_t>(s.eof - p0), it->second.end(), 0);
      ++it;
    }
  }
  return 0;
}

H5FD_class_t make_class() {
  H5FD_class_t c{};
  c.name = "cemdem_checked_posix";
  c.maxaddr = (haddr_t{1} << (8 * sizeof(off_t) - 1)) - 1;
  c.fc_degree = H5F_CLOSE_WEAK;
  c.open = open_file;
  c.close = close_file;
  c.cmp = compare;
  c.query = query;
  c.get_eoa = get_eoa;
  c.set_eoa = set_eoa;
  c.get_eof = get_eof;
  c.get_handle = get_handle;
  c.read = read;
  c.write = write;
  c.truncate = truncate;
  const H5FD_mem_t map[H5FD_MEM_NTYPES] = H5FD_FLMAP_DICHOTOMY;
  std::copy(std::begin(map), std::end(map), std::begin(c.fl_map));
  return c;
}

hid_t driver_id() {
  static const H5FD_class_t cls = make_class();
  static const hid_t id = H5FDregister(&cls);
  if (id < 0)
    throw Error("HDF5: cannot register the cemdem file driver");
  return id;
}

State* state_of(hid_t file) {
  void* h = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &h) < 0 || !h) {
    H5Eclear2(H5E_DEFAULT);
    return nullptr;
  }
  auto* s = static_cast<State*>(h);
  return s->magic == kMagic ? s : nullptr;
}

} // namespace

hid_t checked_fapl() {
  const hid_t id = driver_id();
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0 || H5Pset_driver(fapl, id, nullptr) < 0) {
    if (fapl >= 0)
      H5Pclose(fapl);
    throw Error("HDF5: cannot select the cemdem file driver");
  }
  return fapl;
}

int last_open_error() {
  return t_open_errno;
}

int io_error(hid_t file) {
  const State* s = state_of(file);
  return s ? s->error : 0;
}

void check_io(hid_t file, const std::filesystem::path& name) {
  if (const int e = io_error(file))
    throw_write_error(name.string(), e);
}

void commit_io(hid_t file, const std::filesystem::path& name, bool durable) {
  State* s = state_of(file);
  if (!s)
    throw Error(name.string() + ": not opened through the cemdem file driver");
  if (const int e = commit(*s, durable))
    throw_write_error(name.string(), e);
}

void close_checked(Handle& file, const std::filesystem::path& name) {
  t_close_errno = 0;
  const herr_t r = file.close();
  if (t_close_errno)
    throw_write_error(name.string(), t_close_errno);
  if (r < 0) {
    H5Eclear2(H5E_DEFAULT);
    throw Error(name.string() + ": HDF5 cannot close the file");
  }
}

namespace {
// Compact attribute storage up to HDF5's limit (65,535 attributes); never
// dense, whatever the count falls back to.
void set_compact_attributes(hid_t ocpl) {
  if (H5Pset_attr_phase_change(ocpl, 65535, 0) < 0) {
    H5Eclear2(H5E_DEFAULT);
    throw Error("HDF5: cannot keep attributes compact");
  }
}
} // namespace

Handle compact_attributes() {
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  if (gcpl.get() < 0)
    throw Error("HDF5: cannot make a group creation property list");
  set_compact_attributes(gcpl.get());
  return gcpl;
}

Handle create_checked(const std::filesystem::path& name) {
  Handle fapl(checked_fapl(), H5Pclose);
  if (H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0) {
    H5Eclear2(H5E_DEFAULT);
    throw Error("HDF5: cannot select the 1.10 file format");
  }
  // The root group's attributes (a snapshot file's format and version) too.
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (fcpl.get() < 0)
    throw Error("HDF5: cannot make a file creation property list");
  set_compact_attributes(fcpl.get());
  const hid_t f = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (f < 0 && last_open_error())
    throw_write_error(name.string(), last_open_error());
  Handle h = checked(f, H5Fclose, name, "cannot create");
  check_io(h.get(), name);
  return h;
}

Handle open_checked(const std::filesystem::path& name) {
  Handle fapl(checked_fapl(), H5Pclose);
  return checked(H5Fopen(name.c_str(), H5F_ACC_RDWR, fapl.get()), H5Fclose, name, "cannot open");
}

} // namespace cemdem::hdf5_detail
