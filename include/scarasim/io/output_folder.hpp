// An output folder held by one run (or one batch) from start to end: created if missing, locked
// against every other scarasim process, cleared of the outputs of earlier runs before anything new is
// written. Together with AtomicFile and "summary last", a folder holds either one run's complete set
// of outputs or, after a kill, a clearly incomplete one (no summary file), never a mix.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace scarasim {

/// The files `run` writes into its folder. The first, summary.json, is removed first and written last.
const std::vector<std::string>& run_output_names();

/// Files that exist only under temporary names while a run draws its plots (gnuplot's script and log).
const std::vector<std::string>& run_helper_names();

class OutputFolder {
public:
    /// Whether to wait for another process that holds the folder, or fail at once (OutputError).
    enum class Wait { yes, no };
    /// An exclusive hold (a run, a batch, a merge) or a shared one: the shards of one sharded batch hold
    /// their common folder together, and keep every exclusive holder out meanwhile.
    enum class Access { exclusive, shared };

    /// Creates the folder (and its parents) if missing and locks it: flock on the folder itself, held
    /// until destruction. InputError when `path` exists and is not a folder; OutputError when it cannot
    /// be created or, with Wait::no, is held by another process. While waiting, one line on `notices`.
    OutputFolder(std::string path, Wait wait, std::ostream* notices, Access access = Access::exclusive);
    ~OutputFolder();
    OutputFolder(const OutputFolder&) = delete;
    OutputFolder& operator=(const OutputFolder&) = delete;

    const std::string& path() const { return path_; }
    /// The path of a file in the folder.
    std::string file(const std::string& name) const;

    /// Removes what earlier runs left: `outputs` in order (the summary first, so that the folder is
    /// clearly incomplete from then on), then the temporary files of processes that no longer exist,
    /// for `outputs` and `helpers`, and the names scarasim used before (`plan.csv.tmp`, `.plots.gp`).
    /// Only regular files of these names: never a user's other files, links or devices.
    void clear(const std::vector<std::string>& outputs, const std::vector<std::string>& helpers = {});

    /// Removes the regular file `name` if it is there (outputs of this run that must not stay).
    void remove(const std::string& name);

private:
    std::string path_;
    int fd_ = -1;       ///< the folder, open and locked
    int lock_fd_ = -1;  ///< .scarasim.lock, only where the file system cannot lock a folder (NFS)
};

/// An exclusive lock on a (hidden, empty) lock file, created if missing and left in place: what a shard
/// of a sharded batch holds so that no second process runs the same shard into the same folder. Never
/// waits: OutputError ("... is in use by another scarasim process (pid N)") when another holds it.
class LockFile {
public:
    explicit LockFile(const std::string& path);
    ~LockFile();
    LockFile(const LockFile&) = delete;
    LockFile& operator=(const LockFile&) = delete;

private:
    int fd_ = -1;
};

}  // namespace scarasim
