#pragma once
// The few collectives a distributed run needs, over MPI_COMM_WORLD, on bytes.
//
// Everything a rank sends is packed into one byte buffer per destination;
// one all-to-all moves them. Reductions that must not depend on the order
// messages arrive in are done by gathering the values and summing them in
// rank order (sum_in_rank_order).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <type_traits>
#include <vector>

namespace cemdem::distributed {

// MPI_Init_thread (funneled: OpenMP threads never call MPI) for the lifetime
// of the object; MPI_Finalize at its end.
class MpiSession {
public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// True when the process was started by mpirun (OpenMPI, MPICH or Slurm's
// PMI): then `cemdem run` decomposes.
bool launched_by_mpirun();

using Bytes = std::vector<std::byte>;

int rank();
int ranks();
[[noreturn]] void abort_all(int code);

// Each rank sends out[d] to rank d and receives what rank s sent it in
// result[s] (out.size() == ranks()).
std::vector<Bytes> all_to_all(const std::vector<Bytes>& out);
// The same for doubles with the counts known on both sides (the refresh of
// ghosts, the pair outputs: each rank's send count to d is d's receive
// count from it; a rank sends nothing to itself), in messages to and from
// the ranks with a nonzero count only: a rank's partners, not every rank, as
// an MPI_Alltoallv would visit.
// `recv` must already hold the sum of recv_counts. Returns the number of
// ranks this rank sent to.
int exchange_with_partners(const std::vector<double>& send, const std::vector<int>& send_counts,
                           std::vector<double>& recv, const std::vector<int>& recv_counts);
bool any(bool here);
double max(double here);
std::uint64_t sum(std::uint64_t here);
// The ranks' integers summed element by element on every rank: exact, so
// in no particular order (ExactSum::words(), counts).
std::vector<std::int64_t> sum(const std::vector<std::int64_t>& here);
// Every rank's bytes to rank 0, handed to `take` there one rank at a time in
// rank order (rank 0's own first), so that rank 0 holds one rank's part at a
// time beside what it makes of them; `take` is not called elsewhere. A part
// may exceed 2 GiB (MPI counts are ints): it travels in pieces of at most
// `piece` bytes. A whole state gathered for output reaches 2 GiB in all at
// about 1.7 million bonded grains (1.2 kB each; bench/RESULTS.md, issue 26).
void gather_each(Bytes mine, const std::function<void(Bytes&&)>& take,
                 std::size_t piece = std::size_t{1} << 30);
// The same for a part made in `count` chunks, one at a time by `next`, so
// that a rank holds one chunk of its part, not all of it: rank 0 is handed
// every rank's chunks in rank order, each rank's in the order made.
void gather_chunks(std::size_t count, const std::function<Bytes()>& next,
                   const std::function<void(Bytes&&)>& take,
                   std::size_t piece = std::size_t{1} << 30);
// Every rank's bytes on rank 0, in rank order (empty elsewhere).
std::vector<Bytes> gather(Bytes mine);
// Every rank's bytes on every rank, in rank order.
std::vector<Bytes> all_gather(const Bytes& mine);
// Rank 0's bytes on every rank (any size: in pieces of at most `piece`).
Bytes broadcast(Bytes from_root, std::size_t piece = std::size_t{1} << 30);
// The ranks' values summed on every rank in rank order: the same bits for
// a given rank count, whatever the order the messages arrive in.
std::vector<double> sum_in_rank_order(const std::vector<double>& here);

// Appends / reads trivially copyable values to and from a byte buffer.
inline void put_bytes(Bytes& b, const void* p, std::size_t n) {
  const std::size_t at = b.size();
  b.resize(at + n);
  if (n > 0)
    std::memcpy(b.data() + at, p, n);
}
template <typename T>
void put(Bytes& b, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put_bytes(b, &v, sizeof(T));
}
template <typename T>
void put_span(Bytes& b, std::span<const T> v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put(b, static_cast<std::uint64_t>(v.size()));
  put_bytes(b, v.data(), v.size_bytes());
}

class Reader {
public:
  explicit Reader(std::span<const std::byte> b) : b_(b) {}
  template <typename T>
  T get() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  template <typename T>
  std::vector<T> get_vector() {
    std::vector<T> v(get<std::uint64_t>());
    take(v.data(), v.size() * sizeof(T));
    return v;
  }
  // Reads a vector as get_vector() does, appended to `to` (no copy between).
  template <typename T>
  void append_to(std::vector<T>& to) {
    const auto n = get<std::uint64_t>();
    if (n > (b_.size() - at_) / sizeof(T))
      ended_early();
    const std::size_t at = to.size();
    to.resize(at + n);
    take(to.data() + at, n * sizeof(T));
  }
  bool done() const { return at_ == b_.size(); }

private:
  void take(void* to, std::size_t n);
  [[noreturn]] static void ended_early();
  std::span<const std::byte> b_;
  std::size_t at_ = 0;
};

} // namespace cemdem::distributed
