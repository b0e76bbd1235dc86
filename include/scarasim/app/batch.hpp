// Running many tasks: in parallel, optionally one shard of a sweep, with a batch.csv of results.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace scarasim {

struct BatchOptions {
    std::string output_dir = "out";  ///< one sub-folder per task
    int jobs = 1;                    ///< tasks run at once
    int shard_index = 1;             ///< 1..shard_count: this machine takes tasks k with k % count == index - 1
    int shard_count = 1;
    bool plots = false;
    bool progress = false;           ///< a progress line on the error stream
};

/// Parses "i/N" (1 <= i <= N); throws InputError naming --shard.
void parse_shard(const std::string& text, BatchOptions& options);

/// Runs the tasks, writes <output_dir>/batch.csv (one row per task of this shard, in the given order)
/// and returns the exit code: 0 all ok, 1 some failed, 2 some were bad input.
int run_batch(const std::vector<std::string>& task_files, const BatchOptions& options, std::ostream& out,
              std::ostream& err);

}  // namespace scarasim
