#include "scarasim/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "scarasim/core/error.hpp"

namespace scarasim {

namespace {

// What a file that is not a regular file is, for the message.
const char* kind_of(mode_t mode) {
    if (S_ISDIR(mode)) return "is a directory";
    if (S_ISFIFO(mode)) return "is a FIFO (named pipe)";
    if (S_ISCHR(mode)) return "is a character device";
    if (S_ISBLK(mode)) return "is a block device";
    if (S_ISSOCK(mode)) return "is a socket";
    return "is not a regular file";
}

struct Descriptor {
    int fd = -1;
    ~Descriptor() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

std::size_t utf8_sequence_length(std::string_view text, std::size_t at) {
    const std::size_t left = text.size() - at;
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[at + k]); };
    const auto tail = [&](std::size_t k, unsigned char lo = 0x80, unsigned char hi = 0xBF) {
        return k < left && byte(k) >= lo && byte(k) <= hi;
    };
    const unsigned char c = byte(0);
    if (c < 0x80) return 1;
    if (c >= 0xC2 && c <= 0xDF) return tail(1) ? 2 : 0;
    if (c >= 0xE0 && c <= 0xEF) {
        const bool second = c == 0xE0 ? tail(1, 0xA0) : c == 0xED ? tail(1, 0x80, 0x9F) : tail(1);
        return second && tail(2) ? 3 : 0;
    }
    if (c >= 0xF0 && c <= 0xF4) {
        const bool second = c == 0xF0 ? tail(1, 0x90) : c == 0xF4 ? tail(1, 0x80, 0x8F) : tail(1);
        return second && tail(2) && tail(3) ? 4 : 0;
    }
    return 0;
}

std::size_t invalid_utf8_offset(std::string_view text) {
    for (std::size_t i = 0; i < text.size();) {
        if (static_cast<unsigned char>(text[i]) < 0x80) {
            ++i;
            continue;
        }
        const std::size_t n = utf8_sequence_length(text, i);
        if (n == 0) return i;
        i += n;
    }
    return std::string_view::npos;
}

std::string format_size(double bytes) {
    char buffer[64];
    if (bytes >= 1024.0 * 1024.0) {
        const double mib = bytes / (1024.0 * 1024.0);
        std::snprintf(buffer, sizeof buffer, mib == static_cast<double>(static_cast<long long>(mib)) ? "%.0f MiB" : "%.1f MiB", mib);
    } else if (bytes >= 1024.0) {
        std::snprintf(buffer, sizeof buffer, "%.0f KiB", bytes / 1024.0);
    } else {
        std::snprintf(buffer, sizeof buffer, "%.0f bytes", bytes);
    }
    return buffer;
}

std::string read_input_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
    if (path.empty()) throw InputError("", "an empty name is not a " + what);
    if (path.find('\0') != std::string::npos) throw InputError("", "a file name cannot contain NUL bytes");
    const std::string not_a_file = ", not a " + what;
    auto cannot = [&](const char* doing, int error) {
        return InputError("", std::string(doing) + " the " + what + ": " + std::strerror(error), path);
    };
    // stat first: a FIFO or socket is refused before open() (which would block on a FIFO, fail on a socket).
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) throw cannot("cannot open", errno);
    if (!S_ISREG(info.st_mode)) throw InputError("", kind_of(info.st_mode) + not_a_file, path);
    Descriptor file;
    // O_NONBLOCK: should the path have been replaced by a FIFO since stat, open still does not block.
    file.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (file.fd < 0) throw cannot("cannot open", errno);
    if (::fstat(file.fd, &info) != 0) throw cannot("cannot read", errno);
    if (!S_ISREG(info.st_mode)) throw InputError("", kind_of(info.st_mode) + not_a_file, path);
    const auto too_large = [&](double size) {
        return InputError("", "is " + format_size(size) + "; a " + what + " may have at most " + format_size(static_cast<double>(max_bytes)),
                          path);
    };
    if (static_cast<unsigned long long>(info.st_size) > max_bytes) throw too_large(static_cast<double>(info.st_size));
    // Read to the end whatever st_size said (files in /proc say 0; a file may grow), never past the limit.
    std::string text;
    text.resize(static_cast<std::size_t>(info.st_size) + 1);
    std::size_t used = 0;
    while (true) {
        if (used == text.size()) {
            if (text.size() > max_bytes) throw too_large(static_cast<double>(text.size()));
            text.resize(std::min(max_bytes + 1, std::max<std::size_t>(2 * text.size(), 4096)));
        }
        const ssize_t n = ::read(file.fd, &text[used], text.size() - used);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw cannot("cannot read", errno);
        }
        if (n == 0) break;
        used += static_cast<std::size_t>(n);
        if (used > max_bytes) throw too_large(static_cast<double>(used));
    }
    text.resize(used);
    return text;
}

}  // namespace scarasim
