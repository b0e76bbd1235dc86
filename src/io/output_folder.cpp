#include "scarasim/io/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "scarasim/core/error.hpp"
#include "scarasim/io/output_files.hpp"

namespace scarasim {

namespace fs = std::filesystem;

const std::vector<std::string>& run_output_names() {
    static const std::vector<std::string> names = {"summary.json", "plan.csv",   "sim.csv",   "arm.png",
                                                   "envelope.png", "joints.png", "torques.png", "error.png",
                                                   "phase.png",    "arm.gif",    "energy.png", "tip_speed.png",
                                                   "drives.png"};
    return names;
}

const std::vector<std::string>& run_helper_names() {
    static const std::vector<std::string> names = {"plots.gp", "gnuplot.log"};
    return names;
}

namespace {

std::string in_quotes(const std::string& path) { return "'" + path + "'"; }

// The process that holds a flock on (dev, ino), from /proc/locks; "" when it cannot be told.
std::string lock_holder(int fd) {
    struct stat st;
    if (::fstat(fd, &st) != 0) return "";
    char id[64];
    std::snprintf(id, sizeof id, "%02x:%02x:%lu", major(st.st_dev), minor(st.st_dev), static_cast<unsigned long>(st.st_ino));
    std::ifstream locks("/proc/locks");
    std::string line;
    while (std::getline(locks, line)) {
        if (line.find("->") != std::string::npos || line.find("FLOCK") == std::string::npos) continue;
        std::istringstream fields(line);
        std::string number, kind, advisory, mode, pid, where;
        if (fields >> number >> kind >> advisory >> mode >> pid >> where && where == id && pid != std::to_string(::getpid()))
            return " (pid " + pid + ")";
    }
    return "";
}

enum class Locked { yes, busy, unsupported };

Locked try_lock(int fd, bool block, bool shared = false) {
    for (;;) {
        if (::flock(fd, (shared ? LOCK_SH : LOCK_EX) | (block ? 0 : LOCK_NB)) == 0) return Locked::yes;
        if (errno == EINTR) continue;
        if (errno == EWOULDBLOCK) return Locked::busy;
        return Locked::unsupported;  // EBADF, ENOLCK, EOPNOTSUPP: a file system that cannot lock a folder (NFS)
    }
}

bool same_file(int fd, const std::string& path) {
    struct stat a, b;
    return ::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// Whether the process that made a temporary may still be writing it. Not this process: it clears a
// folder it holds before writing anything there, so a temporary of its pid is an earlier process's.
bool still_writing(long pid) {
    if (pid <= 0 || pid == static_cast<long>(::getpid())) return false;
    return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

void make_folder(const std::string& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode)) throw InputError("", in_quotes(path) + " is not a folder");
        return;
    }
    const int e = errno;
    if (e == ENOTDIR) throw InputError("", "cannot create the output folder " + in_quotes(path) + ": a part of the path is not a folder");
    if (e != ENOENT) throw OutputError("cannot use the output folder " + in_quotes(path) + ": " + describe_write_error(e));
    std::error_code ec;
    fs::create_directories(path, ec);
    if (!ec) return;
    if (ec.value() == ENOTDIR || ec.value() == EEXIST)
        throw InputError("", "cannot create the output folder " + in_quotes(path) + ": a part of the path is not a folder");
    throw OutputError("cannot create the output folder " + in_quotes(path) + ": " + describe_write_error(ec.value()));
}

}  // namespace

OutputFolder::OutputFolder(std::string path, Wait wait, std::ostream* notices, Access access) : path_(std::move(path)) {
    const bool shared = access == Access::shared;
    if (path_.empty()) throw InputError("", "the output folder needs a name");
    auto release = [this] {
        if (lock_fd_ >= 0) ::close(lock_fd_);
        if (fd_ >= 0) ::close(fd_);
        lock_fd_ = fd_ = -1;
    };
    auto cannot_lock = [this](int e) {
        return OutputError("cannot lock the output folder " + in_quotes(path_) + ": " + describe_write_error(e));
    };
    try {
        // The folder may be replaced (removed, made again) while this process waits: the lock counts
        // only once the locked folder is still the one at path_.
        for (int attempt = 0;; ++attempt) {
            make_folder(path_);
            fd_ = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
            if (fd_ < 0) {
                const int e = errno;
                if (e == ENOTDIR) throw InputError("", in_quotes(path_) + " is not a folder");
                if (e == ENOENT && attempt < 100) continue;
                throw OutputError("cannot open the output folder " + in_quotes(path_) + ": " + describe_write_error(e));
            }
            int locked_fd = fd_;
            Locked state = try_lock(fd_, false, shared);
            if (state == Locked::unsupported) {
                lock_fd_ = ::open(file(".scarasim.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
                if (lock_fd_ < 0) throw cannot_lock(errno);
                locked_fd = lock_fd_;
                state = try_lock(lock_fd_, false, shared);
                if (state == Locked::unsupported) throw cannot_lock(errno);
            }
            if (state == Locked::busy) {
                const std::string holder = lock_holder(locked_fd);
                if (wait == Wait::no)
                    throw OutputError("the output folder " + in_quotes(path_) + " is in use by another scarasim process" + holder);
                if (notices)
                    *notices << "scarasim: waiting for " << printable(in_quotes(path_)) << ": another scarasim process" << holder
                             << " is writing there\n"
                             << std::flush;
                if (try_lock(locked_fd, true, shared) != Locked::yes) throw cannot_lock(errno);
            }
            if (same_file(fd_, path_)) return;
            release();
            if (attempt >= 100) throw OutputError("the output folder " + in_quotes(path_) + " keeps being replaced");
        }
    } catch (...) {
        release();
        throw;
    }
}

LockFile::LockFile(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (fd_ < 0) throw OutputError("cannot open the lock file " + in_quotes(path) + ": " + describe_write_error(errno));
    const Locked state = try_lock(fd_, false);
    if (state == Locked::yes) return;
    const int e = errno;
    const std::string holder = state == Locked::busy ? lock_holder(fd_) : "";
    ::close(fd_);
    fd_ = -1;
    if (state == Locked::busy) throw OutputError(in_quotes(path) + " is in use by another scarasim process" + holder);
    throw OutputError("cannot lock " + in_quotes(path) + ": " + describe_write_error(e));
}

LockFile::~LockFile() {
    if (fd_ >= 0) ::close(fd_);
}

OutputFolder::~OutputFolder() {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    if (fd_ >= 0) ::close(fd_);
}

std::string OutputFolder::file(const std::string& name) const {
    return !path_.empty() && path_.back() == '/' ? path_ + name : path_ + "/" + name;
}

void OutputFolder::remove(const std::string& name) {
    const std::string p = file(name);
    struct stat st;
    if (::lstat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::unlink(p.c_str()) != 0 && errno != ENOENT)
        throw OutputError("cannot remove " + in_quotes(p) + ": " + describe_write_error(errno));
}

void OutputFolder::clear(const std::vector<std::string>& outputs, const std::vector<std::string>& helpers) {
    for (const std::string& name : outputs) remove(name);
    std::vector<std::string> names = outputs;
    names.insert(names.end(), helpers.begin(), helpers.end());
    for (const std::string& name : outputs) remove(name + ".tmp");   // the temporary names of earlier versions
    for (const std::string& name : helpers) remove("." + name);      // .plots.gp, .gnuplot.log
    std::error_code ec;
    for (fs::directory_iterator it(path_, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string entry = it->path().filename().string();
        if (entry.size() < 6 || entry[0] != '.') continue;
        for (const std::string& name : names) {
            const auto owner = temporary_owner(entry, name);
            if (owner && !still_writing(*owner)) {  // a live owner may be `scarasim envelope -o` writing here
                remove(entry);
                break;
            }
        }
    }
}

}  // namespace scarasim
