#include "distributed/communicator.h"

#include "base/error.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <mpi.h>
#include <numeric>

namespace cemdem::distributed {

namespace {
void check(int code, const char* what) {
  if (code != MPI_SUCCESS)
    throw Error(std::string("MPI: ") + what + " failed");
}

// The collectives' int counts and displacements: the sum of `counts` must
// be one too.
void check_total(const std::vector<int>& counts, const char* what) {
  std::uint64_t total = 0;
  for (int c : counts)
    total += static_cast<std::uint64_t>(c);
  if (total > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw Error(std::string("MPI: ") + what + " of " + std::to_string(total) +
                " bytes in all, more than 2 GiB");
}
} // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v))
      return true;
  return false;
}

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int ranks() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

void abort_all(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

std::vector<Bytes> all_to_all(const std::vector<Bytes>& out) {
  const int n = ranks();
  std::vector<int> scount(n), sdispl(n), rcount(n), rdispl(n);
  for (int d = 0; d < n; ++d) {
    if (out[d].size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw Error("MPI: a message of more than 2 GiB");
    scount[d] = static_cast<int>(out[d].size());
  }
  check(MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Alltoall");
  check_total(scount, "an all-to-all");
  check_total(rcount, "an all-to-all");
  std::exclusive_scan(scount.begin(), scount.end(), sdispl.begin(), 0);
  std::exclusive_scan(rcount.begin(), rcount.end(), rdispl.begin(), 0);
  Bytes send(static_cast<std::size_t>(sdispl[n - 1] + scount[n - 1]));
  for (int d = 0; d < n; ++d)
    std::copy(out[d].begin(), out[d].end(), send.begin() + sdispl[d]);
  Bytes recv(static_cast<std::size_t>(rdispl[n - 1] + rcount[n - 1]));
  check(MPI_Alltoallv(send.data(), scount.data(), sdispl.data(), MPI_BYTE, recv.data(),
                      rcount.data(), rdispl.data(), MPI_BYTE, MPI_COMM_WORLD),
        "MPI_Alltoallv");
  std::vector<Bytes> in(n);
  for (int s = 0; s < n; ++s)
    in[s].assign(recv.begin() + rdispl[s], recv.begin() + rdispl[s] + rcount[s]);
  return in;
}

int exchange_with_partners(const std::vector<double>& send, const std::vector<int>& send_counts,
                           std::vector<double>& recv, const std::vector<int>& recv_counts) {
  // A tag of its own: these messages never match another exchange's.
  constexpr int kTag = 7;
  const int n = ranks(), me = rank();
  std::vector<MPI_Request> requests;
  requests.reserve(2 * static_cast<std::size_t>(n));
  std::size_t at = 0;
  for (int s = 0; s < n; ++s) {
    if (recv_counts[s] > 0 && s != me) {
      requests.emplace_back();
      check(MPI_Irecv(recv.data() + at, recv_counts[s], MPI_DOUBLE, s, kTag, MPI_COMM_WORLD,
                      &requests.back()),
            "MPI_Irecv");
    }
    at += static_cast<std::size_t>(recv_counts[s]);
  }
  int partners = 0;
  at = 0;
  for (int d = 0; d < n; ++d) {
    if (send_counts[d] > 0 && d != me) {
      requests.emplace_back();
      check(MPI_Isend(send.data() + at, send_counts[d], MPI_DOUBLE, d, kTag, MPI_COMM_WORLD,
                      &requests.back()),
            "MPI_Isend");
      ++partners;
    }
    at += static_cast<std::size_t>(send_counts[d]);
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE),
        "MPI_Waitall");
  return partners;
}

bool any(bool here) {
  int v = here ? 1 : 0, r = 0;
  check(MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "MPI_Allreduce");
  return r != 0;
}

double max(double here) {
  double r = 0;
  check(MPI_Allreduce(&here, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  return r;
}

std::uint64_t sum(std::uint64_t here) {
  std::uint64_t r = 0;
  check(MPI_Allreduce(&here, &r, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
  return r;
}

std::vector<std::int64_t> sum(const std::vector<std::int64_t>& here) {
  std::vector<std::int64_t> r(here.size());
  check(MPI_Allreduce(here.data(), r.data(), static_cast<int>(here.size()), MPI_INT64_T, MPI_SUM,
                      MPI_COMM_WORLD),
        "MPI_Allreduce");
  return r;
}

namespace {

// A size, then the bytes in pieces of at most `piece` (MPI counts are ints).
void send_in_pieces(const Bytes& b, std::size_t piece) {
  std::uint64_t size = b.size();
  check(MPI_Send(&size, 1, MPI_UINT64_T, 0, 0, MPI_COMM_WORLD), "MPI_Send");
  for (std::size_t at = 0; at < b.size(); at += piece)
    check(MPI_Send(b.data() + at, static_cast<int>(std::min(piece, b.size() - at)), MPI_BYTE, 0, 0,
                   MPI_COMM_WORLD),
          "MPI_Send");
}

Bytes receive_in_pieces(int from, std::size_t piece) {
  std::uint64_t size = 0;
  check(MPI_Recv(&size, 1, MPI_UINT64_T, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  Bytes b(size);
  for (std::size_t at = 0; at < b.size(); at += piece)
    check(MPI_Recv(b.data() + at, static_cast<int>(std::min(piece, b.size() - at)), MPI_BYTE, from,
                   0, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
  return b;
}

} // namespace

void gather_chunks(std::size_t count, const std::function<Bytes()>& next,
                   const std::function<void(Bytes&&)>& take, std::size_t piece) {
  piece = std::clamp<std::size_t>(piece, 1, std::numeric_limits<int>::max());
  if (rank() != 0) {
    const std::uint64_t n = count;
    check(MPI_Send(&n, 1, MPI_UINT64_T, 0, 0, MPI_COMM_WORLD), "MPI_Send");
    for (std::size_t c = 0; c < count; ++c)
      send_in_pieces(next(), piece);
    return;
  }
  for (std::size_t c = 0; c < count; ++c)
    take(next());
  for (int s = 1; s < ranks(); ++s) {
    std::uint64_t n = 0;
    check(MPI_Recv(&n, 1, MPI_UINT64_T, s, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    for (std::uint64_t c = 0; c < n; ++c)
      take(receive_in_pieces(s, piece));
  }
}

void gather_each(Bytes mine, const std::function<void(Bytes&&)>& take, std::size_t piece) {
  gather_chunks(
      1, [&mine] { return std::move(mine); }, take, piece);
}

std::vector<Bytes> gather(Bytes mine) {
  std::vector<Bytes> out;
  gather_each(std::move(mine), [&out](Bytes&& part) { out.push_back(std::move(part)); });
  return out;
}

std::vector<Bytes> all_gather(const Bytes& mine) {
  const int n = ranks();
  if (mine.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("MPI: an all-gather of a part of more than 2 GiB");
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(n), displ(n);
  check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Allgather");
  check_total(counts, "an all-gather");
  std::exclusive_scan(counts.begin(), counts.end(), displ.begin(), 0);
  Bytes all(static_cast<std::size_t>(displ[n - 1] + counts[n - 1]));
  check(MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), displ.data(),
                       MPI_BYTE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  std::vector<Bytes> out;
  for (int s = 0; s < n; ++s)
    out.emplace_back(all.begin() + displ[s], all.begin() + displ[s] + counts[s]);
  return out;
}

Bytes broadcast(Bytes from_root, std::size_t piece) {
  piece = std::clamp<std::size_t>(piece, 1, std::numeric_limits<int>::max());
  std::uint64_t n = from_root.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  from_root.resize(n);
  for (std::size_t at = 0; at < from_root.size(); at += piece)
    check(MPI_Bcast(from_root.data() + at, static_cast<int>(std::min(piece, from_root.size() - at)),
                    MPI_BYTE, 0, MPI_COMM_WORLD),
          "MPI_Bcast");
  return from_root;
}

std::vector<double> sum_in_rank_order(const std::vector<double>& here) {
  const int n = ranks();
  const int m = static_cast<int>(here.size());
  std::vector<double> all(static_cast<std::size_t>(m) * n);
  check(MPI_Allgather(here.data(), m, MPI_DOUBLE, all.data(), m, MPI_DOUBLE, MPI_COMM_WORLD),
        "MPI_Allgather");
  std::vector<double> s(m, 0.0);
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < m; ++k)
      s[k] += all[static_cast<std::size_t>(r) * m + k];
  return s;
}

void Reader::ended_early() {
  throw Error("MPI: a message ended early");
}

void Reader::take(void* to, std::size_t n) {
  if (n > b_.size() - at_)
    ended_early();
  std::memcpy(to, b_.data() + at_, n);
  at_ += n;
}

} // namespace cemdem::distributed
