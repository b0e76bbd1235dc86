#include "scarasim/io/plot_data.hpp"

#include <algorithm>
#include <cmath>

#include "scarasim/model/kinematics.hpp"

namespace scarasim {

template <std::size_t N>
RowDecimator<N>::RowDecimator(std::size_t total, std::size_t max_rows) {
    // Each bucket keeps up to 1 + 2N rows; enough buckets that those stay within max_rows.
    const std::size_t per_bucket = 1 + 2 * N, buckets = std::max<std::size_t>(1, max_rows / per_bucket);
    bucket_ = total <= max_rows ? 1 : (total + buckets - 1) / buckets;
    kept_.reserve(std::min(total, max_rows) + per_bucket);
}

template <std::size_t N>
void RowDecimator<N>::add(const Row& row) {
    const std::size_t in_bucket = seen_ % bucket_;
    if (bucket_ == 1) {
        kept_.push_back(row);
        ++seen_;
        return;
    }
    if (in_bucket == 0) {
        close_bucket();
        candidates_.assign(1, {seen_, row});
        for (std::size_t c = 0; c < N; ++c) min_at_[c] = max_at_[c] = 0;
    } else {
        // Candidate k of this bucket is the row where some column is at its minimum or maximum so far.
        const std::size_t k = candidates_.size();
        bool keep = false;
        for (std::size_t c = 0; c < N; ++c) {
            if (row[c] < candidates_[min_at_[c]].second[c]) min_at_[c] = k, keep = true;
            if (row[c] > candidates_[max_at_[c]].second[c]) max_at_[c] = k, keep = true;
        }
        if (keep) candidates_.push_back({seen_, row});
        // Drop candidates no column points to any more (keeps the bucket's memory bounded by 1 + 2N).
        if (candidates_.size() > 4 * N + 2) {
            std::vector<bool> used(candidates_.size(), false);
            used[0] = true;
            for (std::size_t c = 0; c < N; ++c) used[min_at_[c]] = used[max_at_[c]] = true;
            std::vector<std::size_t> remap(candidates_.size(), 0);
            std::vector<std::pair<std::size_t, Row>> compact;
            for (std::size_t i = 0; i < candidates_.size(); ++i)
                if (used[i]) {
                    remap[i] = compact.size();
                    compact.push_back(candidates_[i]);
                }
            for (std::size_t c = 0; c < N; ++c) min_at_[c] = remap[min_at_[c]], max_at_[c] = remap[max_at_[c]];
            candidates_.swap(compact);
        }
    }
    ++seen_;
}

template <std::size_t N>
void RowDecimator<N>::close_bucket() {
    if (candidates_.empty()) return;
    std::vector<bool> used(candidates_.size(), false);
    used[0] = true;
    for (std::size_t c = 0; c < N; ++c) used[min_at_[c]] = used[max_at_[c]] = true;
    for (std::size_t i = 0; i < candidates_.size(); ++i)  // candidates are in row order already
        if (used[i]) kept_.push_back(candidates_[i].second);
    candidates_.clear();
}

template <std::size_t N>
const std::vector<typename RowDecimator<N>::Row>& RowDecimator<N>::rows() {
    close_bucket();
    return kept_;
}

template class RowDecimator<plan_col::count>;
template class RowDecimator<sim_col::count>;
template class RowDecimator<drive_col::count>;

AnimationTiming AnimationTiming::of(double duration, double speed) {
    AnimationTiming a;
    a.speed = speed > 0.0 && std::isfinite(speed) ? speed : 1.0;
    const double shown = std::max(0.0, duration) / a.speed * 100.0;  // [1/100 s] the animation lasts
    a.delay_cs = std::max(4, static_cast<int>(std::ceil(shown / static_cast<double>(kMaxFrames - 1) - 1e-9)));
    // floor(shown / delay) + 1 frames: frames x delay exceeds the shown time by at most one delay.
    a.frames = static_cast<std::size_t>(std::floor(shown / a.delay_cs + 1e-9)) + 1;
    a.frames = std::min(std::max<std::size_t>(a.frames, 2), kMaxFrames);
    return a;
}

PlotRecorder::PlotRecorder(std::size_t plan_rows, std::size_t sim_rows, std::size_t frames, bool drives)
    : plan_(plan_rows, kMaxPlotRows),
      sim_(sim_rows, kMaxPlotRows),
      drives_(drives ? plan_rows : 0, kMaxPlotRows),
      has_drives_(drives),
      plan_rows_(plan_rows),
      sim_rows_(sim_rows),
      frame_count_(std::max<std::size_t>(frames, 2)) {}

void PlotRecorder::plan_row(const PlanRow& r) {
    const TrajectorySample& p = r.sample;
    if (p.solvable)
        plan_.add({p.t, rad_to_deg(p.q[0]), rad_to_deg(p.q[1]), rad_to_deg(p.qd[0]), rad_to_deg(p.qd[1]),
                   rad_to_deg(p.qdd[0]), rad_to_deg(p.qdd[1]), r.tau[0], r.tau[1], p.x.x(), p.x.y(), p.xd.norm()});
    if (p.solvable && has_drives_)
        drives_.add({p.t, rad_per_s_to_rpm(r.w_m[0]), rad_per_s_to_rpm(r.w_m[1]), r.tau_m[0], r.tau_m[1]});
    // The points it cannot reach, spread over the plan (a long infeasible plan has millions).
    const std::size_t stride = std::max<std::size_t>(1, plan_rows_ / kMaxMarks);
    if (!p.reachable && unreachable_seen_++ % stride == 0 && data_.unreachable.size() < 2 * kMaxMarks)
        data_.unreachable.push_back(p.x);
    ++plan_seen_;
}

void PlotRecorder::sim_row(const SimRow& r) {
    sim_.add({r.t, rad_to_deg(r.q[0]), rad_to_deg(r.q[1]), rad_to_deg(r.qd[0]), rad_to_deg(r.qd[1]), rad_to_deg(r.qdd[0]),
              rad_to_deg(r.qdd[1]), r.tau[0], r.tau[1], r.x.x(), r.x.y(), r.xd.norm(), r.e_xy * 1e3,
              rad_to_deg(r.q[0] - r.q_ref[0]), rad_to_deg(r.q[1] - r.q_ref[1]), r.energy});
    // Frames at evenly spaced rows of the expected run (row (rows - 1) i / (count - 1)).
    const std::size_t last = std::max<std::size_t>(1, sim_rows_ - 1);
    auto due = [&](std::size_t& i, std::size_t count) {
        bool any = false;
        while (i < count && last * i / (count - 1) == sim_seen_) ++i, any = true;
        return any;
    };
    if (due(next_frame_, frame_count_)) data_.frames.emplace_back(r.t, r.q);
    last_q_ = r.q;
    last_t_ = r.t;
    ++sim_seen_;
}

const PlotData& PlotRecorder::data() {
    data_.plan = plan_.rows();
    data_.sim = sim_.rows();
    if (has_drives_) data_.drives = drives_.rows();
    if (sim_seen_ > 0 && sim_seen_ < sim_rows_ && (data_.frames.empty() || data_.frames.back().first < last_t_))
        data_.frames.emplace_back(last_t_, last_q_);  // stopped early: its last row ends the frames
    return data_;
}

}  // namespace scarasim
