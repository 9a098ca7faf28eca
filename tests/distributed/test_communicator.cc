// The collectives of distributed/communicator.h on bytes, under mpirun (3
// ranks): parts split into pieces smaller than themselves arrive whole, in
// rank order, on rank 0, and so do parts made in chunks; a broadcast in
// pieces arrives whole on every rank;
// a message read past its end is refused. The pieces stand in for MPI's int
// counts, which a whole state gathered for output passes at about 1.7
// million bonded grains. With --large (label slow: 2 GiB on two ranks), the
// last rank's part is 2^31 + 13 bytes, sent in the default pieces. Exit
// status 0 when every check holds on every rank.

#include "base/error.h"
#include "dem/exact_sum.h"
#include "distributed/communicator.h"

#include <cmath>
#include <cstdio>
#include <string>

using namespace cemdem::distributed;

namespace {

int failures = 0;

void expect(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "test_communicator (rank %d): %s\n", rank(), what.c_str());
    ++failures;
  }
}

// Rank r's part: 11 r + 3 bytes (rank 0: 3; none empty but one, below), each
// a function of the rank and its position.
Bytes part_of(int r) {
  Bytes b(static_cast<std::size_t>(r == 2 ? 0 : 11 * r + 3));
  for (std::size_t k = 0; k < b.size(); ++k)
    b[k] = static_cast<std::byte>((31 * r + 7 * k) & 0xff);
  return b;
}

} // namespace

// A part beyond MPI's int counts from the last rank, its bytes checked on
// rank 0 without a second copy.
void large_part() {
  constexpr std::size_t size = (std::size_t{1} << 31) + 13;
  const auto byte = [](std::size_t k) {
    return static_cast<std::byte>((k * 131 + k / 4099) & 0xff);
  };
  Bytes mine;
  if (rank() == ranks() - 1) {
    mine.resize(size);
    for (std::size_t k = 0; k < size; ++k)
      mine[k] = byte(k);
  }
  int next = 0;
  gather_each(std::move(mine), [&](Bytes&& got) {
    const bool last = next == ranks() - 1;
    bool same = got.size() == (last ? size : 0);
    for (std::size_t k = 0; same && k < got.size(); ++k)
      same = got[k] == byte(k);
    expect(same, "rank " + std::to_string(next) + "'s large part differs");
    ++next;
  });
}

int main(int argc, char** argv) {
  MpiSession mpi(argc, argv);
  if (argc > 1 && std::string(argv[1]) == "--large") {
    large_part();
    return failures == 0 ? 0 : 1;
  }
  for (std::size_t piece : {std::size_t{1}, std::size_t{4}, std::size_t{7}, std::size_t{1} << 30}) {
    const std::string at = " (pieces of " + std::to_string(piece) + " bytes)";
    int next = 0;
    gather_each(
        part_of(rank()),
        [&](Bytes&& got) {
          expect(rank() == 0, "gather_each handed a part to a rank other than 0" + at);
          expect(got == part_of(next), "rank " + std::to_string(next) + "'s part differs" + at);
          ++next;
        },
        piece);
    expect(rank() != 0 || next == ranks(), "rank 0 got " + std::to_string(next) + " parts" + at);

    Bytes from_root = rank() == 0 ? part_of(3) : Bytes{};
    expect(broadcast(std::move(from_root), piece) == part_of(3), "the broadcast differs" + at);
  }
  // Rank r's part in r + 1 chunks (rank 2's chunks all empty), made one at a
  // time: rank 0 takes them in rank order, each rank's in the order made.
  {
    const auto chunk_of = [](int r, int c) {
      Bytes b = part_of(r);
      b.push_back(static_cast<std::byte>(c));
      if (r == 2)
        b.clear();
      return b;
    };
    int made = 0;
    std::vector<std::pair<int, int>> expected;
    for (int r = 0; r < ranks(); ++r)
      for (int c = 0; c <= r; ++c)
        expected.emplace_back(r, c);
    std::size_t next = 0;
    gather_chunks(
        static_cast<std::size_t>(rank() + 1), [&] { return chunk_of(rank(), made++); },
        [&](Bytes&& got) {
          const bool known = next < expected.size();
          expect(known && got == chunk_of(expected[next].first, expected[next].second),
                 "gather_chunks: chunk " + std::to_string(next) + " differs");
          ++next;
        },
        5);
    expect(made == rank() + 1, "gather_chunks made " + std::to_string(made) + " chunks");
    expect(rank() != 0 || next == expected.size(),
           "gather_chunks: rank 0 got " + std::to_string(next) + " chunks");
  }

  const std::vector<Bytes> all = gather(part_of(rank()));
  expect(all.size() == (rank() == 0 ? static_cast<std::size_t>(ranks()) : 0),
         "gather: " + std::to_string(all.size()) + " parts");
  for (std::size_t r = 0; r < all.size(); ++r)
    expect(all[r] == part_of(static_cast<int>(r)), "gather: part " + std::to_string(r));

  Bytes b;
  put_span<double>(b, std::vector<double>{1.5, -2.0, 3.25});
  std::vector<double> into{7.0};
  Reader(b).append_to(into);
  expect(into == std::vector<double>{7.0, 1.5, -2.0, 3.25}, "append_to");
  b.pop_back();
  bool refused = false;
  try {
    Reader(b).append_to(into);
  } catch (const cemdem::Error&) {
    refused = true;
  }
  expect(refused, "a truncated vector was read");

  // An exact sum split over the ranks and added up as integers: the bits of
  // one sum of every term, which cancel to 1.5 + 2^-40 exactly.
  cemdem::ExactSum whole, mine;
  for (int k = 0; k < 1000; ++k) {
    const double t = std::ldexp(1.0 + k, k % 97 - 48);
    for (double x : {t, -t, k == 7 ? 1.5 : 0.0, k == 11 ? std::ldexp(1.0, -40) : 0.0}) {
      whole += x;
      if (k % ranks() == rank())
        mine += x;
    }
  }
  const auto w = mine.words();
  const std::vector<std::int64_t> summed = sum(std::vector<std::int64_t>(w.begin(), w.end()));
  const double over_ranks =
      cemdem::ExactSum::from_words(
          std::span<const std::int64_t, cemdem::ExactSum::kWords>(summed.data(), summed.size()))
          .value();
  expect(over_ranks == whole.value() && whole.value() == 1.5 + std::ldexp(1.0, -40),
         "the exact sum over the ranks differs");

  return failures == 0 ? 0 : 1;
}
