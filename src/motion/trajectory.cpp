#include "scarasim/motion/trajectory.hpp"

#include <algorithm>

namespace scarasim {

CartesianJointPoint cartesian_joint_point(const RobotModel& model, const Path& path, Elbow elbow, double s) {
    CartesianJointPoint c;
    c.tip = path.at(s);
    const IkSolution ik = inverse_kinematics(model, c.tip.p, elbow);
    c.reachable = ik.ok();
    c.solvable = ik.status == IkStatus::ok || ik.status == IkStatus::outside_joint_limit;
    c.joint.q = ik.q;
    const JointRates dq = joint_velocity(model, c.joint.q, c.tip.dp);
    const JointRates ddq = joint_acceleration(model, c.joint.q, dq.value, c.tip.ddp);
    c.joint.dq = dq.value;
    c.joint.ddq = ddq.value;
    c.damped = dq.damped || ddq.damped;
    return c;
}

JointPath cartesian_joint_path(const RobotModel& model, const Path& path, Elbow elbow) {
    return [&model, &path, elbow](double s) { return cartesian_joint_point(model, path, elbow, s).joint; };
}

double Segment::duration() const {
    return std::visit([](const auto& m) { return m.scaling.duration(); }, motion);
}

const TimeScaling& Segment::scaling() const {
    return std::visit([](const auto& m) -> const TimeScaling& { return m.scaling; }, motion);
}

std::vector<double> Segment::breakpoints() const {
    std::vector<double> times = scaling().breakpoints();
    if (const auto* cart = std::get_if<CartesianMotion>(&motion)) {
        double s = 0.0;
        const auto& pieces = cart->path.pieces();
        for (size_t k = 0; k + 1 < pieces.size(); ++k) times.push_back(cart->scaling.time_at(s += piece_length(pieces[k])));
        std::sort(times.begin(), times.end());
        times.erase(std::unique(times.begin(), times.end()), times.end());
    }
    return times;
}

Trajectory::Trajectory(const RobotModel& model, Vec2 start_q, std::vector<Segment> segments)
    : model_(model), start_q_(std::move(start_q)), segments_(std::move(segments)) {
    double t = 0.0;
    for (Segment& s : segments_) {
        s.start_time = t;
        t += s.duration();
    }
}

double Trajectory::duration() const { return segments_.empty() ? 0.0 : segments_.back().end_time(); }

TrajectorySample Trajectory::sample_segment(size_t index, double tau) const {
    const Segment& segment = segments_[index];
    TrajectorySample out;
    out.t = segment.start_time + tau;
    out.segment = static_cast<int>(index);
    if (const auto* joint = std::get_if<JointMotion>(&segment.motion)) {
        const ScalarState s = joint->scaling.at(tau);
        const Vec2 dq = joint->q1 - joint->q0;
        out.q = tau >= joint->scaling.duration() ? joint->q1 : Vec2(joint->q0 + dq * s.s);
        out.qd = dq * s.sd;
        out.qdd = dq * s.sdd;
        out.reachable = within_joint_limits(model_, out.q);
        out.x = tip_position(model_, out.q);
        const Mat2 j = jacobian(model_, out.q);
        out.xd = j * out.qd;
        out.xdd = j * out.qdd + jacobian_derivative(model_, out.q, out.qd) * out.qd;
        return out;
    }
    const auto& cart = std::get<CartesianMotion>(segment.motion);
    const ScalarState s = cart.scaling.at(tau);
    const CartesianJointPoint c = cartesian_joint_point(model_, cart.path, cart.elbow, s.s);
    out.x = c.tip.p;
    out.xd = c.tip.dp * s.sd;
    out.xdd = c.tip.ddp * (s.sd * s.sd) + c.tip.dp * s.sdd;
    out.reachable = c.reachable;
    out.solvable = c.solvable;
    out.damped = c.damped;
    out.q = c.joint.q;
    out.qd = c.joint.dq * s.sd;
    out.qdd = c.joint.dq * s.sdd + c.joint.ddq * (s.sd * s.sd);
    return out;
}

TrajectorySample Trajectory::sample(double t) const {
    if (segments_.empty() || t < 0.0) {
        TrajectorySample rest;
        rest.t = t;
        rest.q = start_q_;
        rest.x = tip_position(model_, start_q_);
        return rest;
    }
    // The segment that contains t; at a junction the later one (equal states there).
    auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                               [](double time, const Segment& s) { return time < s.start_time; });
    size_t i = static_cast<size_t>(it - segments_.begin()) - 1;
    if (t >= duration()) {
        i = segments_.size() - 1;
        TrajectorySample end = sample_segment(i, segments_[i].duration());
        end.t = t;
        end.qd.setZero();
        end.qdd.setZero();
        end.xd.setZero();
        end.xdd.setZero();
        return end;
    }
    return sample_segment(i, t - segments_[i].start_time);
}

Vec2 Trajectory::end_q() const {
    if (segments_.empty()) return start_q_;
    return sample_segment(segments_.size() - 1, segments_.back().duration()).q;
}

}  // namespace scarasim
