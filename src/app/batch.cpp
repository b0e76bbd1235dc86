#include "scarasim/app/batch.hpp"

#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "scarasim/core/error.hpp"
#include "scarasim/io/output_files.hpp"
#include "scarasim/app/run.hpp"
#include "scarasim/io/task_file.hpp"

namespace scarasim {

void parse_shard(const std::string& text, BatchOptions& options) {
    const size_t slash = text.find('/');
    try {
        if (slash == std::string::npos) throw std::invalid_argument("");
        size_t used_i = 0, used_n = 0;
        const int i = std::stoi(text.substr(0, slash), &used_i);
        const int n = std::stoi(text.substr(slash + 1), &used_n);
        if (used_i != slash || used_n != text.size() - slash - 1 || n < 1 || i < 1 || i > n) throw std::invalid_argument("");
        options.shard_index = i;
        options.shard_count = n;
    } catch (const std::exception&) {
        throw InputError("--shard", "'" + text + "' is not i/N with 1 <= i <= N (e.g. 3/8)");
    }
}

namespace {

struct Outcome {
    std::string name, file, status, error, folder;
    int exit_code = 0;
    double duration = 0.0, peak_tau1 = 0.0, peak_tau2 = 0.0, max_e_xy = 0.0;
};

std::string csv_text(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return out + "\"";
}

}  // namespace

int run_batch(const std::vector<std::string>& files, const BatchOptions& options, std::ostream& out, std::ostream& err) {
    std::vector<size_t> mine;
    for (size_t k = 0; k < files.size(); ++k)
        if (static_cast<int>(k % static_cast<size_t>(options.shard_count)) == options.shard_index - 1) mine.push_back(k);
    std::filesystem::create_directories(options.output_dir);

    // Load first (serially: cheap), so that folder names are known and unique.
    std::vector<Outcome> outcomes(mine.size());
    std::vector<std::optional<Task>> tasks(mine.size());
    std::map<std::string, int> used;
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
        const int n = used[o.name]++;
        o.folder = o.name + (n ? "-" + std::to_string(n + 1) : "");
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
                std::ostringstream log;
                try {
                    const RunResult r = run_task(*tasks[i], ro, log);
                    o.status = r.status;
                    o.exit_code = r.exit_code;
                    o.error = r.error;
                    if (r.plan) {
                        o.duration = r.plan->metrics.duration;
                        o.peak_tau1 = r.plan->metrics.peak_tau[0];
                        o.peak_tau2 = r.plan->metrics.peak_tau[1];
                    }
                    if (r.simulation) o.max_e_xy = r.simulation->max_e_xy;
                } catch (...) {
                    const ErrorOutcome e = outcome_of(std::current_exception());
                    o.status = e.status;
                    o.exit_code = e.exit_code;
                    o.error = e.message;
                }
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

    AtomicFile csv((std::filesystem::path(options.output_dir) / "batch.csv").string());
    csv.stream() << "index,name,file,folder,status,exit_code,duration,peak_tau1,peak_tau2,max_e_xy,error\n";
    int worst = 0, failed = 0;
    for (size_t i = 0; i < mine.size(); ++i) {
        const Outcome& o = outcomes[i];
        csv.stream() << mine[i] << ',' << csv_text(o.name) << ',' << csv_text(o.file) << ',' << csv_text(o.folder) << ','
                     << o.status << ',' << o.exit_code << ',' << format_number(o.duration) << ','
                     << format_number(o.peak_tau1) << ',' << format_number(o.peak_tau2) << ','
                     << format_number(o.max_e_xy) << ',' << csv_text(o.error) << '\n';
        if (o.exit_code != 0) {
            ++failed;
            err << "scarasim batch: " << o.file << ": " << o.error << "\n";
        }
        worst = std::max(worst, o.exit_code);
    }
    csv.commit();
    out << mine.size() - static_cast<size_t>(failed) << " of " << mine.size() << " tasks ok";
    if (options.shard_count > 1) out << " (shard " << options.shard_index << "/" << options.shard_count << ")";
    out << "; results in " << (std::filesystem::path(options.output_dir) / "batch.csv").string() << "\n";
    return worst;
}

}  // namespace scarasim
