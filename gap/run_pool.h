#pragma once
// Runs a campaign's simulations as child processes of the cemdem program,
// caches them by a hash of their inputs, and shares them out over MPI ranks.
//
// Cache: CACHE/<hash>/ holds a finished run (its summary.json says
// "completed"); the hash covers the template's text, every --set line and the
// program's version, so a second diagnosis reuses every run it shares with the
// first, and a rebuilt program (another hash of its bytes) makes them anew. A
// run is made in CACHE/<hash>.part/ and renamed when it finished, so
// an interrupted campaign leaves no half run that looks whole.
//
// Jobs: up to `jobs` runs at once, each with the campaign's threads per run.
// Ranks: under mpirun (OMPI_COMM_WORLD_RANK / PMI_RANK in the environment)
// rank r makes the runs k with k mod size = r of every batch, then waits for
// the others' to appear in the shared cache (CACHE/<hash>.lock marks a run in
// the making, also against another diagnosis on the same cache); every rank derives the same
// batches from the same inputs, so no messages are needed.

#include "gap/campaign.h"

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace cemdem::gap {

struct PoolOptions {
  std::filesystem::path program; // the cemdem executable
  std::filesystem::path cache;   // the run cache directory
  int jobs = 1;
  bool progress = true;
};

// This process's rank and the number of ranks (0 and 1 outside mpirun).
struct RankInfo {
  int rank = 0, size = 1;
};
RankInfo rank_from_environment();

class RunPool {
public:
  RunPool(const Campaign& campaign, PoolOptions options);

  // The cache directory of a request (whether it exists or not).
  std::filesystem::path directory(const RunRequest& r) const;
  // Makes every request not yet in the cache (this rank's share) and waits for
  // all; returns their directories in the order given. `what` names the batch
  // in the progress line. Throws Error naming the run and its log when a run
  // fails.
  std::vector<std::filesystem::path> run(const std::vector<RunRequest>& requests,
                                         const std::string& what, std::ostream& log);

  std::size_t runs_made() const { return made_; }
  std::size_t runs_reused() const { return reused_; }
  double seconds_running() const { return seconds_; }

private:
  void make(const std::vector<std::size_t>& todo, const std::vector<RunRequest>& requests,
            const std::string& what, std::ostream& log);

  const Campaign& campaign_;
  PoolOptions options_;
  RankInfo rank_;
  std::string program_hash_; // of the executable's bytes: another build, other runs
  std::size_t made_ = 0, reused_ = 0;
  double seconds_ = 0;
};

// FNV-1a 64 of the text, as 16 hex digits.
std::string hash_hex(const std::string& text);

} // namespace cemdem::gap
