#include "scarasim/io/plots.hpp"

#include <fcntl.h>
#include <gnuplot-iostream.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "scarasim/core/error.hpp"
#include "scarasim/io/output_files.hpp"
#include "scarasim/model/kinematics.hpp"
#include "scarasim/model/workspace.hpp"

namespace scarasim {

namespace {

namespace fs = std::filesystem;

constexpr const char* kEnvelopePalette =
    "set palette defined (0 '#ffffff', 1 '#c6dbef', 2 '#fdd0a2', 3 '#c7e9c0')\n"
    "set palette maxcolors 4\nset cbrange [-0.5:3.5]\nunset colorbox\n";

std::string gp_quote(const std::string& s) {  // gnuplot single-quoted string
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
}

// A title with user text (task names with '_' or '^'), shown literally rather than as enhanced text.
std::string gp_title(const std::string& s) { return gp_quote(s) + " noenhanced"; }

struct Num {
    double v;
};
std::ostream& operator<<(std::ostream& os, Num n) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", n.v);
    return os << b;
}


void envelope_data(std::ostream& s, const RobotModel& model) {
    const EnvelopeGrid grid = compute_envelope(model);
    s << "$envelope << EOD\n";
    for (int iy = 0; iy < grid.n; ++iy) {
        for (int ix = 0; ix < grid.n; ++ix)
            s << Num{grid.x0 + ix * grid.step} << ' ' << Num{grid.y0 + iy * grid.step} << ' ' << int(grid.at(ix, iy)) << '\n';
        s << '\n';
    }
    s << "EOD\n";
    for (int elbow = 0; elbow < 2; ++elbow) {
        s << (elbow == 0 ? "$bound_righty" : "$bound_lefty") << " << EOD\n";
        for (const EnvelopeCurve& c : envelope_boundary(model)) {
            if (c.elbow != elbow) continue;
            for (const Vec2& p : c.points) s << Num{p.x()} << ' ' << Num{p.y()} << '\n';
            s << "\n";
        }
        s << "EOD\n";
    }
}

// Plot clauses that draw the envelope (image, boundaries, legend keys).
std::string envelope_layers(bool legend) {
    std::string out = "$envelope using 1:2:3 with image notitle, "
                      "$bound_righty with lines lw 1.5 lc rgb '#2171b5' title 'limit boundary, righty', "
                      "$bound_lefty with lines lw 1.5 dt 2 lc rgb '#d94801' title 'limit boundary, lefty'";
    if (legend)
        out += ", keyentry with boxes fs solid 1.0 fc rgb '#c7e9c0' title 'reachable, both elbows', "
               "keyentry with boxes fs solid 1.0 fc rgb '#c6dbef' title 'righty only', "
               "keyentry with boxes fs solid 1.0 fc rgb '#fdd0a2' title 'lefty only'";
    return out;
}

void xy_frame(std::ostream& s, const RobotModel& model, const std::string& title) {
    const double r = model.reach() * 1.08;
    s << "set title " << gp_title(title) << "\nset size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
      << "set xrange [" << Num{-r} << ":" << Num{r} << "]\nset yrange [" << Num{-r} << ":" << Num{r} << "]\n"
      << "set key outside right top box opaque\nset grid\n";
}

void reset_frame(std::ostream& s) {
    s << "unset title\nset size noratio\nset autoscale xy\nset offsets 0, 0, 0, 0\nset key default\n"
         "set key inside top right box opaque\n";
}

// gnuplot reports errors as '"file", line N: message' (warnings say so); it also prints notes such as
// "100 frames in animation sequence" that are not errors.
bool is_gnuplot_error(const std::string& line) {
    if (line.find("arning") != std::string::npos) return false;
    if (line.find("rror") != std::string::npos) return true;
    const size_t at = line.find("line ");
    return at != std::string::npos && at + 5 < line.size() && std::isdigit(static_cast<unsigned char>(line[at + 5]));
}

// The program `name` as execvp would find it on PATH; "" when there is none.
std::string find_program(const std::string& name) {
    const char* env = std::getenv("PATH");
    const std::string path = env ? env : "/bin:/usr/bin";
    size_t begin = 0;
    for (;;) {
        const size_t end = path.find(':', begin);
        std::string folder = path.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
        if (folder.empty()) folder = ".";
        const std::string candidate = folder + "/" + name;
        struct stat st;
        if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
            return candidate;
        if (end == std::string::npos) return "";
        begin = end + 1;
    }
}

// Writes gnuplot's script; an error names the folder (the script's name is of no use to anyone).
void write_script(const std::string& path, const std::string& text) {
    auto fail = [&](int e) {
        throw OutputError("cannot write the plots into '" + fs::path(path).parent_path().string() + "': " +
                          describe_write_error(e));
    };
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) fail(errno);
    const char* p = text.data();
    size_t left = text.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int e = n < 0 ? errno : EIO;
            ::close(fd);
            fail(e);
        }
        p += n;
        left -= static_cast<size_t>(n);
    }
    if (::close(fd) != 0 && errno != EINTR) fail(errno);
}

std::string sh_quote(const std::string& s) {  // a POSIX shell word
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// Runs gnuplot through gnuplot-iostream on the script file (gnuplot reads a pipe line by line and
// slowly: the pipe only says `load`), with its output and errors in `log`; returns its exit status
// (-1 when it never reported one). The shell appends gnuplot's status to the log and exits 0 itself, so
// that gnuplot-iostream's pclose succeeds (it would print "pclose returned error"), and it reads the
// pipe to its end after gnuplot stops, so that writing to it never meets a closed pipe.
//
// gnuplot gets gnuplot_seconds() (`timeout`; a gnuplot that hangs is killed, status 124) and dies with
// scarasim (`setpriv --pdeathsig`, on the shell and on gnuplot itself: a run killed while plotting leaves
// no gnuplot behind to write into the folder after the next run has cleared it). Both are util-linux and
// coreutils commands; without them gnuplot runs as it is.
constexpr const char* kStatusMark = "scarasim: gnuplot exit status ";
int gnuplot_seconds() {  // 120 s, or SCARASIM_GNUPLOT_TIMEOUT (whole seconds, 1 to 86400)
    const char* env = std::getenv("SCARASIM_GNUPLOT_TIMEOUT");
    int s = 0;
    if (env && std::from_chars(env, env + std::strlen(env), s).ec == std::errc() && s >= 1 && s <= 86400) return s;
    return 120;
}

int run_gnuplot(const std::string& program, const std::string& script, const std::string& log) {
    const bool guard = !find_program("setpriv").empty() && !find_program("timeout").empty();
    const std::string dies_with_parent = guard ? "setpriv --pdeathsig KILL -- " : "";
    const std::string gnuplot =
        guard ? "timeout -k 5 " + std::to_string(gnuplot_seconds()) + " " + dies_with_parent + sh_quote(program) : sh_quote(program);
    const std::string shell = dies_with_parent + gnuplot + " >" + sh_quote(log) + " 2>&1; echo \"" + kStatusMark + "$?\" >>" +
                              sh_quote(log) + "; cat >/dev/null";
    {
        Gnuplot gp(guard ? "exec " + dies_with_parent + "sh -c " + sh_quote(shell) : shell);
        gp << "load " << gp_quote(script) << "\n";
        gp.flush();
    }  // waits for the shell
    std::ifstream in(log);
    std::string line;
    int status = -1;
    while (std::getline(in, line))
        if (line.rfind(kStatusMark, 0) == 0) status = std::atoi(line.c_str() + std::strlen(kStatusMark));
    return status;
}

// Whether a file gnuplot wrote is a whole image: a PNG ends with its IEND chunk, a GIF with ';'.
// A PNG cut short (disk full) or an empty file is not.
bool complete_image(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return false;
    const std::streamoff size = in.tellg();
    if (size < 16) return false;
    in.seekg(0);
    char head[4] = {};
    in.read(head, 4);
    const bool png = head[1] == 'P' && head[2] == 'N' && head[3] == 'G';
    const bool gif = head[0] == 'G' && head[1] == 'I' && head[2] == 'F';
    char tail[8] = {};
    in.seekg(size - 8);
    in.read(tail, 8);
    if (!in) return false;
    if (png) return std::string(tail, 8) == std::string("IEND\xae\x42\x60\x82", 8);
    if (gif) return tail[7] == ';';
    return true;  // another format: nothing to check
}

std::string trimmed(const std::string& line) {
    const size_t a = line.find_first_not_of(" \t\r"), b = line.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string() : line.substr(a, b - a + 1);
}

// A private folder under $TMPDIR (or /tmp) for outputs that go to a device, FIFO or standard output.
struct ScratchFolder {
    std::string path;
    ScratchFolder() {
        const char* base = std::getenv("TMPDIR");
        std::string pattern = std::string(base && *base ? base : "/tmp") + "/scarasim-XXXXXX";
        if (!::mkdtemp(pattern.data()))
            throw OutputError("cannot make a temporary folder in " + pattern.substr(0, pattern.size() - 16) + ": " +
                              describe_write_error(errno));
        path = pattern;
    }
    ScratchFolder(const ScratchFolder&) = delete;
    ScratchFolder& operator=(const ScratchFolder&) = delete;
    ~ScratchFolder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

struct Renderer {
    const PlotInput& in;
    std::ostringstream s;
    std::vector<std::pair<std::string, std::string>> outputs;  // temporary, final
    fs::path dir;               // where the outputs go
    std::string work;           // where their temporaries are made: beside them, so that publishing is a rename
    std::string single_output;  // the one output's final path when it is not dir/<name> (scarasim envelope -o)
    std::vector<std::string> temporaries;  // removed at the end unless published

    Renderer(const PlotInput& input, fs::path output_dir, std::string work_dir)
        : in(input), dir(std::move(output_dir)), work(std::move(work_dir)) {}
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;
    ~Renderer() {
        for (const std::string& t : temporaries) ::unlink(t.c_str());
    }

    std::string temporary(const std::string& name) {
        temporaries.push_back(temporary_name(work, name));
        return temporaries.back();
    }

    void output(const std::string& name, const std::string& terminal) {
        const std::string final_path = single_output.empty() ? (dir / name).string() : single_output;
        outputs.emplace_back(temporary(name), final_path);
        s << "set terminal " << terminal << "\nset output " << gp_quote(outputs.back().first) << "\n";
    }

    void data() {
        envelope_data(s, *in.model);
        const PlotData* d = in.data;
        if (has_plan()) {
            block("$plan", d->plan);
            s << "$unreachable << EOD\n";
            for (const Vec2& p : d->unreachable) s << Num{p.x()} << ' ' << Num{p.y()} << '\n';
            if (d->unreachable.empty()) s << "NaN NaN\n";
            s << "EOD\n$targets << EOD\n";
            for (size_t k = 0; k < in.trajectory->segments().size(); ++k) {
                const Vec2 p = in.trajectory->sample_segment(k, in.trajectory->segments()[k].duration()).x;
                s << Num{p.x()} << ' ' << Num{p.y()} << '\n';
            }
            s << "EOD\n";
        }
        if (has_sim()) block("$sim", d->sim);
        // The arm at evenly spaced instants: base, elbow, tip, blank line.
        s << "$arms << EOD\n";
        std::vector<Vec2> poses;
        if (has_sim() && !d->sim_poses.empty()) {
            poses = d->sim_poses;
        } else if (in.trajectory) {
            for (int k = 0; k < 7; ++k) poses.push_back(in.trajectory->sample(in.trajectory->duration() * k / 6.0).q);
        } else {
            poses.push_back(in.start_q);
        }
        for (const Vec2& q : poses) {
            const ArmPose pose = forward_kinematics(*in.model, q);
            s << "0 0\n" << Num{pose.elbow.x()} << ' ' << Num{pose.elbow.y()} << '\n'
              << Num{pose.tip.x()} << ' ' << Num{pose.tip.y()} << "\n\n";
        }
        const Vec2 start = tip_position(*in.model, in.start_q);
        s << "EOD\n$start << EOD\n" << Num{start.x()} << ' ' << Num{start.y()} << "\nEOD\n";
    }

    // A gnuplot data block of rows of numbers.
    template <typename Rows>
    void block(const char* name, const Rows& rows) {
        s << name << " << EOD\n";
        for (const auto& row : rows) {
            for (size_t c = 0; c < row.size(); ++c) s << (c ? " " : "") << Num{row[c]};
            s << '\n';
        }
        s << "EOD\n";
    }

    bool has_plan() const { return in.data && in.trajectory && !in.data->plan.empty(); }
    bool has_sim() const { return in.data && !in.data->sim.empty(); }

    void arm() {
        output("arm.png", "pngcairo size 1100,900 enhanced font 'sans,11'");
        xy_frame(s, *in.model, in.title + ": arm over the work envelope");
        s << kEnvelopePalette << "plot " << envelope_layers(false);
        if (has_plan()) s << ", $plan using 8:9 with lines lw 2 dt 2 lc rgb '#08519c' title 'planned tip path'";
        if (has_sim()) s << ", $sim using 8:9 with lines lw 1.5 lc rgb '#cb181d' title 'simulated tip path'";
        s << ", $arms with linespoints lw 3 pt 7 ps 0.9 lc rgb '#404040' title 'arm at 7 instants'"
          << ", $start with points pt 7 ps 2 lc rgb '#238b45' title 'start'";
        if (has_plan())
            s << ", $targets with points pt 9 ps 1.8 lc rgb '#6a51a3' title 'segment targets'"
              << ", $unreachable with points pt 2 ps 1.2 lw 2 lc rgb '#e31a1c' title 'unreachable / elbow change'";
        s << "\n";
        reset_frame(s);
    }

    void envelope(const std::string& name = "envelope.png") {
        output(name, "pngcairo size 1100,900 enhanced font 'sans,11'");
        xy_frame(s, *in.model, "work envelope of " + in.model->parameters().name);
        s << kEnvelopePalette << "plot " << envelope_layers(true) << "\n";
        reset_frame(s);
    }

    void joints() {
        if (!has_plan() && !has_sim()) return;
        output("joints.png", "pngcairo size 1100,900 enhanced font 'sans,11'");
        s << "set multiplot layout 2,1 title " << gp_title(in.title + ": joint motion") << "\nset grid\nset xlabel 't [s]'\n";
        auto panel = [&](const char* ylabel, int c1, int c2, const char* what) {
            s << "set ylabel '" << ylabel << "'\nplot ";
            bool first = true;
            auto sep = [&] { s << (first ? "" : ", "); first = false; };
            if (has_sim()) {
                sep();
                s << "$sim using 1:" << c1 << " with lines lw 2 lc rgb '#cb181d' title '" << what << "_1 simulated', "
                  << "$sim using 1:" << c2 << " with lines lw 2 lc rgb '#08519c' title '" << what << "_2 simulated'";
            }
            if (has_plan()) {
                sep();
                s << "$plan using 1:" << c1 << " with lines lw 1.5 dt 2 lc rgb '#fc9272' title '" << what << "_1 planned', "
                  << "$plan using 1:" << c2 << " with lines lw 1.5 dt 2 lc rgb '#6baed6' title '" << what << "_2 planned'";
            }
            s << "\n";
        };
        panel("q [deg]", 2, 3, "q");
        panel("dq/dt [deg/s]", 4, 5, "qd");
        s << "unset multiplot\n";
        reset_frame(s);
    }

    void torques() {
        if (!has_plan() && !has_sim()) return;
        output("torques.png", "pngcairo size 1100,700 enhanced font 'sans,11'");
        s << "set title " << gp_title(in.title + ": joint torques") << "\nset offsets 0, 0, graph 0.08, graph 0.08\nset grid\nset xlabel 't [s]'\nset ylabel 'torque [N m]'\nplot ";
        bool first = true;
        auto sep = [&] { s << (first ? "" : ", "); first = false; };
        if (has_sim()) {
            sep();
            s << "$sim using 1:6 with lines lw 2 lc rgb '#cb181d' title 'tau_1 applied', "
              << "$sim using 1:7 with lines lw 2 lc rgb '#08519c' title 'tau_2 applied'";
        }
        if (has_plan()) {
            sep();
            s << "$plan using 1:6 with lines lw 1.5 dt 2 lc rgb '#fc9272' title 'tau_1 planned (inverse dynamics)', "
              << "$plan using 1:7 with lines lw 1.5 dt 2 lc rgb '#6baed6' title 'tau_2 planned (inverse dynamics)'";
        }
        if (const auto& max = in.model->parameters().max_torque) {
            s << ", " << Num{(*max)[0]} << " with lines lw 1 dt 4 lc rgb '#cb181d' title 'limit joint 1', "
              << Num{-(*max)[0]} << " with lines lw 1 dt 4 lc rgb '#cb181d' notitle, "
              << Num{(*max)[1]} << " with lines lw 1 dt 4 lc rgb '#08519c' title 'limit joint 2', "
              << Num{-(*max)[1]} << " with lines lw 1 dt 4 lc rgb '#08519c' notitle";
        }
        s << "\n";
        reset_frame(s);
    }

    void error() {
        if (!has_sim() || !has_plan()) return;
        output("error.png", "pngcairo size 1100,800 enhanced font 'sans,11'");
        s << "set multiplot layout 2,1 title " << gp_title(in.title + ": tracking error (simulated - planned)")
          << "\nset grid\nset xlabel 't [s]'\n"
          << "set ylabel 'tip error |e_{xy}| [mm]'\nplot $sim using 1:10 with lines lw 2 lc rgb '#cb181d' title '|e_{xy}|'\n"
          << "set ylabel 'joint error [deg]'\nplot $sim using 1:11 with lines lw 2 lc rgb '#cb181d' title 'q_1 - q_{1,ref}', "
          << "$sim using 1:12 with lines lw 2 lc rgb '#08519c' title 'q_2 - q_{2,ref}'\nunset multiplot\n";
        reset_frame(s);
    }

    // Phase plane of the time-optimal segments: path speed against path position with the limit curves,
    // the profile coloured by the limit that binds.
    void phase() {
        if (!in.trajectory) return;
        std::ostringstream d;
        double offset = 0.0;
        bool any = false;
        d << "$phase << EOD\n";
        for (const Segment& seg : in.trajectory->segments()) {
            const TimeScaling* scaling = std::visit([](const auto& m) { return &m.scaling; }, seg.motion);
            const auto* optimal = std::get_if<TimeOptimalProfile>(&scaling->profile());
            if (!optimal) continue;
            any = true;
            for (const PhasePoint& p : optimal->phase()) {
                const int code = p.binding.kind == LimitKind::torque ? 1 : p.binding.kind == LimitKind::velocity ? 2 : 3;
                auto finite = [](double v) { return std::isfinite(v) ? v : NAN; };
                d << Num{offset + p.s} << ' ' << Num{p.sd} << ' ' << Num{finite(p.sd_velocity)} << ' '
                  << Num{finite(p.sd_dynamic)} << ' ' << Num{p.sd_controllable} << ' ' << code << '\n';
            }
            d << "\n";
            offset += optimal->distance();
        }
        d << "EOD\n";
        if (!any) return;
        s << d.str();
        output("phase.png", "pngcairo size 1100,700 enhanced font 'sans,11'");
        s << "set title " << gp_title(in.title + ": phase plane of the time-optimal segments") << "\n"
          << "set grid\nset xlabel 'path position s [path unit: m for Cartesian, 0..1 for joint moves]'\n"
          << "set ylabel 'path speed ds/dt [unit/s]'\nset yrange [0:*]\nset offsets 0, 0, graph 0.1, 0\n"
          << "set palette defined (1 '#cb181d', 2 '#2171b5', 3 '#238b45')\nset cbrange [1:3]\nunset colorbox\n"
          << "plot $phase using 1:3 with lines lw 1.5 dt 2 lc rgb '#2171b5' title 'joint-velocity limit curve', "
          << "$phase using 1:4 with lines lw 1.5 dt 4 lc rgb '#cb181d' title 'all limits (maximum velocity curve)', "
          << "$phase using 1:5 with lines lw 1 lc rgb '#888888' title 'controllable (can still stop)', "
          << "$phase using 1:2:6 with lines lw 3 lc palette notitle, "
          << "keyentry with lines lw 3 lc rgb '#cb181d' title 'time-optimal: torque limit binds', "
          << "keyentry with lines lw 3 lc rgb '#2171b5' title 'velocity limit binds', "
          << "keyentry with lines lw 3 lc rgb '#238b45' title 'acceleration limit binds'\n"
          << "set yrange [*:*]\n";
        reset_frame(s);
    }

    void animation() {
        if (!in.animate) return;
        if (!in.data || in.data->frames.empty()) return;
        output("arm.gif", "gif animate delay 4 loop 0 size 640,640 font 'sans,10'");
        const double r = in.model->reach() * 1.08;
        s << "set size ratio -1\nset xrange [" << Num{-r} << ":" << Num{r} << "]\nset yrange [" << Num{-r} << ":" << Num{r}
          << "]\nset grid\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset key off\n";
        for (const auto& [t, q] : in.data->frames) {
            const ArmPose pose = forward_kinematics(*in.model, q);
            s << "set title " << gp_title(in.title + "  t = " + std::to_string(t).substr(0, 5) + " s") << "\n"
              << "plot $bound_righty with lines lc rgb '#9ecae1', $bound_lefty with lines dt 2 lc rgb '#fdae6b'";
            if (has_plan()) s << ", $plan using 8:9 with lines dt 2 lc rgb '#08519c'";
            s << ", '-' with linespoints lw 4 pt 7 lc rgb '#404040'\n0 0\n" << Num{pose.elbow.x()} << ' '
              << Num{pose.elbow.y()} << '\n' << Num{pose.tip.x()} << ' ' << Num{pose.tip.y()} << "\ne\n";
        }
        reset_frame(s);
    }

    // Runs gnuplot on the script and publishes the outputs it wrote; returns their names. Throws
    // GnuplotError with the reason when gnuplot is missing or fails or its outputs are incomplete,
    // OutputError when they cannot be written.
    std::vector<std::string> run() {
        const std::string gnuplot = find_program("gnuplot");
        if (gnuplot.empty()) throw GnuplotError("gnuplot not found on PATH");
        // gnuplot reads a pipe line by line and slowly: the script goes into a file it is given.
        const std::string script = temporary("plots.gp"), log = temporary("gnuplot.log");
        s << "set output\nprint 'scarasim: done'\n";
        write_script(script, s.str());
        const int status = run_gnuplot(gnuplot, script, log);
        std::ifstream in_log(log);
        std::string line, problems;
        int shown = 0;
        bool done = false;
        while (std::getline(in_log, line)) {
            if (line == "scarasim: done") done = true;
            else if (line.rfind(kStatusMark, 0) == 0) continue;
            else if (is_gnuplot_error(line) && shown++ < 3) problems += (problems.empty() ? "" : "; ") + trimmed(line);
        }
        if (status != 0) {
            const std::string how = status < 0     ? "did not report how it ended"
                                    : status == 124 ? "did not finish within " + std::to_string(gnuplot_seconds()) + " s"
                                    : status > 128 ? "was killed by signal " + std::to_string(status - 128)
                                                   : "exited with status " + std::to_string(status);
            throw GnuplotError("gnuplot " + how + (problems.empty() ? "" : ": " + problems));
        }
        if (!problems.empty()) throw GnuplotError("gnuplot failed: " + problems);
        if (!done) throw GnuplotError("gnuplot stopped before the end of the script");
        for (const auto& [tmp, final_path] : outputs) {
            if (complete_image(tmp)) continue;
            const std::string what = "gnuplot wrote no complete " + fs::path(final_path).filename().string();
            // gnuplot says nothing when its image does not fit on the disk
            struct statvfs fs_state;
            if (::statvfs(work.c_str(), &fs_state) == 0 &&
                static_cast<double>(fs_state.f_bavail) * static_cast<double>(fs_state.f_frsize) < 65536.0)
                throw OutputError("cannot write '" + final_path + "': " + describe_write_error(ENOSPC) + "; " + what);
            throw GnuplotError(what);
        }
        std::vector<std::string> names;
        for (const auto& [tmp, final_path] : outputs) {
            AtomicFile::publish(tmp, final_path);
            temporaries.erase(std::find(temporaries.begin(), temporaries.end(), tmp));
            names.push_back(fs::path(final_path).filename().string());
        }
        return names;
    }
};

}  // namespace

std::vector<std::string> render_run_plots(const PlotInput& input, const std::string& dir) {
    Renderer r(input, fs::path(dir), dir);
    r.data();
    r.arm();
    r.envelope();
    r.joints();
    r.torques();
    r.error();
    r.phase();
    r.animation();
    return r.run();
}

void render_envelope_plot(const RobotModel& model, const std::string& png_path) {
    PlotInput input;
    input.model = &model;
    // Refuses a folder or a disk before gnuplot runs. A regular file gets its temporary beside it; a
    // device, FIFO or standard output ("-") one in a private folder, copied through when complete.
    const OutputTarget target = OutputTarget::of(png_path);
    std::optional<ScratchFolder> scratch;
    std::string work;
    if (target.kind == OutputTarget::Kind::replace) {
        work = fs::path(target.resolved).parent_path().string();
        if (work.empty()) work = ".";
    } else {
        scratch.emplace();
        work = scratch->path;
    }
    Renderer r(input, fs::path(work), work);
    r.single_output = png_path;
    envelope_data(r.s, model);
    r.envelope();
    r.run();
}

}  // namespace scarasim
