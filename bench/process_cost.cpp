// The cost of whole processes, measured side by side: each command is started N times, round-robin
// (A B C A B C ...), so that all of them see the same machine load; for each run the CPU time of the
// process and its threads (the kernel's task clock, from exec to exit: exec, the loader, page faults,
// the program, exit), its page faults and its wall time from fork to wait are recorded. Prints, per
// command, the median and the quartiles over the N runs.
//
// Usage: process_cost N COMMAND... [:: COMMAND...]...   e.g.
//   process_cost 200 /bin/true :: ./hello :: build/scarasim run configs/free_swing.yaml --no-plots -q -o /tmp/x
// Output: one line a command, "cpu_ms_median cpu_ms_q1 cpu_ms_q3 faults_median wall_ms_median command".
// Linux only (perf_event_open for the task clock, so /proc/sys/kernel/perf_event_paranoid <= 2 or root).
#include <linux/perf_event.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fcntl.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <time.h>
#include <vector>

namespace {

int open_counter(pid_t pid, uint32_t type, uint64_t config) {
    perf_event_attr attr;
    std::memset(&attr, 0, sizeof attr);
    attr.size = sizeof attr;
    attr.type = type;
    attr.config = config;
    attr.disabled = 1;
    attr.enable_on_exec = 1;
    attr.inherit = 1;  // the process's threads too
    return static_cast<int>(syscall(SYS_perf_event_open, &attr, pid, -1, -1, 0));
}

double now_ns() {
    timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

struct Run {
    double cpu_ms, wall_ms, faults;
};

// Starts `argv` once with its output to /dev/null; the counters open on the child before it execs.
Run run_once(const std::vector<char*>& argv) {
    int go[2];
    if (pipe2(go, O_CLOEXEC) != 0) std::perror("pipe2"), std::exit(1);
    const double t0 = now_ns();
    const pid_t pid = fork();
    if (pid < 0) std::perror("fork"), std::exit(1);
    if (pid == 0) {
        char c;
        close(go[1]);
        if (read(go[0], &c, 1) != 1) _exit(126);
        const int null = open("/dev/null", O_WRONLY);
        dup2(null, 1);
        dup2(null, 2);
        execv(argv[0], argv.data());
        _exit(127);
    }
    close(go[0]);
    const int clock = open_counter(pid, PERF_TYPE_SOFTWARE, PERF_COUNT_SW_TASK_CLOCK);
    const int faults = open_counter(pid, PERF_TYPE_SOFTWARE, PERF_COUNT_SW_PAGE_FAULTS);
    if (clock < 0 || faults < 0) std::perror("perf_event_open"), std::exit(1);
    if (write(go[1], "x", 1) != 1) std::perror("write"), std::exit(1);
    close(go[1]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    const double t1 = now_ns();
    uint64_t ns = 0, nf = 0;
    if (read(clock, &ns, sizeof ns) != sizeof ns || read(faults, &nf, sizeof nf) != sizeof nf)
        std::perror("read counter"), std::exit(1);
    close(clock);
    close(faults);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::fprintf(stderr, "process_cost: %s failed (status %d)\n", argv[0], status);
        std::exit(1);
    }
    return {1e-6 * static_cast<double>(ns), 1e-6 * (t1 - t0), static_cast<double>(nf)};
}

double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double at = q * static_cast<double>(v.size() - 1);
    const size_t i = static_cast<size_t>(at);
    const double f = at - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: process_cost N COMMAND... [:: COMMAND...]...\n");
        return 2;
    }
    const int n = std::atoi(argv[1]);
    std::vector<std::vector<char*>> commands(1);
    for (int i = 2; i < argc; ++i) {
        if (std::strcmp(argv[i], "::") == 0) {
            commands.emplace_back();
            continue;
        }
        commands.back().push_back(argv[i]);
    }
    for (auto& c : commands) {
        if (c.empty()) std::fprintf(stderr, "process_cost: empty command\n"), std::exit(2);
        c.push_back(nullptr);
    }
    std::vector<std::vector<Run>> runs(commands.size());
    for (auto& c : commands) run_once(c);  // warm the page cache
    for (int k = 0; k < n; ++k)
        for (size_t c = 0; c < commands.size(); ++c) runs[c].push_back(run_once(commands[c]));
    for (size_t c = 0; c < commands.size(); ++c) {
        std::vector<double> cpu, wall, faults;
        for (const Run& r : runs[c]) cpu.push_back(r.cpu_ms), wall.push_back(r.wall_ms), faults.push_back(r.faults);
        std::string name;
        for (size_t i = 0; commands[c][i]; ++i) (name += i ? " " : "") += commands[c][i];
        std::printf("%.3f %.3f %.3f %.0f %.3f %s\n", quantile(cpu, 0.5), quantile(cpu, 0.25), quantile(cpu, 0.75),
                    quantile(faults, 0.5), quantile(wall, 0.5), name.c_str());
    }
}
