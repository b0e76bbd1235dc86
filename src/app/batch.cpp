#include "scarasim/app/batch.hpp"

#include <charconv>
#include <string_view>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <optional>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "scarasim/core/error.hpp"
#include "scarasim/io/output_files.hpp"
#include "scarasim/io/output_folder.hpp"
#include "scarasim/app/run.hpp"
#include "scarasim/io/task_file.hpp"

namespace scarasim {

void parse_shard(const std::string& text, BatchOptions& options) {
    // Digits only on both sides of one '/': no signs, spaces, hex or exponents.
    auto whole = [](std::string_view digits, int& value) {
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
        return !digits.empty() && digits.front() != '-' && ec == std::errc() && end == digits.data() + digits.size();
    };
    const size_t slash = text.find('/');
    int i = 0, n = 0;
    const std::string_view all(text);
    if (slash == std::string::npos || !whole(all.substr(0, slash), i) || !whole(all.substr(slash + 1), n) || n < 1 ||
        i < 1 || i > n)
        throw InputError("--shard", "'" + text + "' is not i/N with 1 <= i <= N (e.g. 3/8)");
    options.shard_index = i;
    options.shard_count = n;
}

namespace {

struct Outcome {
    std::string name, file, status, error, folder, warnings;
    int exit_code = 0;
    // Figures of a task that ran to the end; none (an empty cell) when it failed, was invalid or has no
    // such figure (no motion: no plan; no reference: no tracking error).
    std::optional<double> duration, peak_tau1, peak_tau2, max_e_xy;
    // With drives, of a feasible plan: peak/curve, RMS/rated and J_load / (N^2 J_m) of joints 1 and 2.
    std::optional<std::array<DriveSizing, 2>> drives;
};

std::string cell(const std::optional<double>& v) { return v ? format_number(*v) : std::string(); }

const char* status_of(int exit_code) { return exit_code == 0 ? "ok" : exit_code == 2 ? "invalid" : "failed"; }

// A text cell (RFC 4180): control characters as \xNN (a CR among them), quoted where it holds a comma,
// a quote or a line feed, each line feed written as a space so that a row stays one line.
std::string csv_text(const std::string& s) {
    const std::string p = printable(s);  // no terminal escape sequences in a text file either
    if (p.find_first_of(",\"\n") == std::string::npos) return p;
    std::string out = "\"";
    for (char c : p) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return out + "\"";
}

}  // namespace

int run_batch(const std::vector<std::string>& files, const BatchOptions& options, std::ostream& out, std::ostream& err) {
    std::vector<size_t> mine;
    for (size_t k = 0; k < files.size(); ++k)
        if (static_cast<int>(k % static_cast<size_t>(options.shard_count)) == options.shard_index - 1) mine.push_back(k);
    // The batch holds its folder from start to end (a second batch into it waits) and, inside, each
    // task's folder while that task runs, without waiting: a process only ever waits holding no lock,
    // so no two can wait for each other. batch.csv goes first and is written last, like summary.json.
    OutputFolder folder(options.output_dir, OutputFolder::Wait::yes, &err);
    folder.clear({"batch.csv"});

    // Load first (serially: cheap), so that folder names are known and unique.
    std::vector<Outcome> outcomes(mine.size());
    std::vector<std::optional<Task>> tasks(mine.size());
    std::set<std::string> used;
    for (size_t i = 0; i < mine.size(); ++i) {
        Outcome& o = outcomes[i];
        o.file = files[mine[i]];
        try {
            tasks[i] = load_task(o.file);
            o.name = tasks[i]->name;
        } catch (...) {
            const ErrorOutcome e = outcome_of(std::current_exception());
            o.name = o.file;
            o.status = e.status;
            o.exit_code = e.exit_code;
            o.error = e.message;
            continue;
        }
        // One folder per task: name, name-2, name-3, ... skipping any already taken ("a-2" may be a name).
        o.folder = o.name;
        for (int n = 2; !used.insert(o.folder).second; ++n) o.folder = o.name + "-" + std::to_string(n);
    }

    std::atomic<size_t> next{0}, finished{0};
    std::mutex progress_mutex;
    auto worker = [&] {
        for (size_t i = next++; i < mine.size(); i = next++) {
            Outcome& o = outcomes[i];
            if (tasks[i]) {
                RunOptions ro;
                ro.output_dir = (std::filesystem::path(options.output_dir) / o.folder).string();
                ro.plots = options.plots;
                ro.quiet = true;
                ro.wait_for_folder = false;
                std::ostringstream log, warnings;
                ro.warnings = &warnings;
                try {
                    const RunResult r = run_task(*tasks[i], ro, log);
                    o.exit_code = r.exit_code;
                    o.status = status_of(r.exit_code);
                    o.error = r.error;
                    if (r.exit_code == 0 && r.plan) {
                        o.duration = r.plan->metrics.duration;
                        o.peak_tau1 = r.plan->metrics.peak_tau[0];
                        o.peak_tau2 = r.plan->metrics.peak_tau[1];
                    }
                    if (r.exit_code == 0 && r.simulation && r.plan) o.max_e_xy = r.simulation->max_e_xy;
                    if (r.plan && r.plan->feasible()) o.drives = r.plan->drives;
                } catch (...) {
                    const ErrorOutcome e = outcome_of(std::current_exception());
                    o.status = e.status;
                    o.exit_code = e.exit_code;
                    o.error = e.message;
                }
                o.warnings = warnings.str();
            }
            const size_t done = ++finished;
            if (options.progress) {
                std::lock_guard<std::mutex> lock(progress_mutex);
                err << "\r[" << done << "/" << mine.size() << "] " << o.status << " " << o.name << "\033[K" << std::flush;
            }
        }
    };
    std::vector<std::thread> pool;
    const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<size_t>(1, mine.size()))));
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    if (options.progress && !mine.empty()) err << "\n";

    AtomicFile csv(folder.file("batch.csv"));
    // The drive columns come after the contract's, when a task of the batch has drives.
    const bool drives = std::any_of(outcomes.begin(), outcomes.end(), [](const Outcome& o) { return o.drives.has_value(); });
    csv.stream() << "index,name,file,folder,status,exit_code,duration,peak_tau1,peak_tau2,max_e_xy,error"
                 << (drives ? ",motor_peak_ratio1,motor_peak_ratio2,motor_rms_ratio1,motor_rms_ratio2,inertia_ratio1,inertia_ratio2" : "")
                 << "\n";
    int worst = 0, failed = 0;
    for (size_t i = 0; i < mine.size(); ++i) {
        const Outcome& o = outcomes[i];
        csv.stream() << mine[i] << ',' << csv_text(o.name) << ',' << csv_text(o.file) << ',' << csv_text(o.folder) << ','
                     << o.status << ',' << o.exit_code << ',' << cell(o.duration) << ',' << cell(o.peak_tau1) << ','
                     << cell(o.peak_tau2) << ',' << cell(o.max_e_xy) << ',' << csv_text(o.error);
        if (drives) {
            auto figure = [&](double DriveSizing::*field, int j) {
                if (!o.drives) return std::string();
                const double v = (*o.drives)[static_cast<size_t>(j)].*field;
                return std::isfinite(v) ? format_number(v) : std::string();
            };
            for (auto field : {&DriveSizing::peak_ratio, &DriveSizing::rms_ratio, &DriveSizing::inertia_ratio})
                csv.stream() << ',' << figure(field, 0) << ',' << figure(field, 1);
        }
        csv.stream() << '\n';
        std::istringstream warnings(o.warnings);  // "scarasim: warning: ..." of the task, named by its file
        for (std::string line; std::getline(warnings, line);)
            err << "scarasim batch: " << printable(o.file) << ": " << printable(line.rfind("scarasim: ", 0) == 0 ? line.substr(10) : line) << "\n";
        if (o.exit_code != 0) {
            ++failed;
            err << "scarasim batch: " << printable(o.file) << ": " << printable(o.error) << "\n";
        }
        worst = std::max(worst, o.exit_code);
    }
    csv.commit();
    out << mine.size() - static_cast<size_t>(failed) << " of " << mine.size() << " tasks ok";
    if (options.shard_count > 1) out << " (shard " << options.shard_index << "/" << options.shard_count << ")";
    out << "; results in " << folder.file("batch.csv") << "\n";
    return worst;
}

}  // namespace scarasim
