#include "scarasim/motion/time_optimal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "scarasim/core/error.hpp"
#include "scarasim/model/dynamics.hpp"

namespace scarasim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A limit may be exceeded at a grid point by rounding only: this much of it.
constexpr double kRowTolerance = 1e-11;
// Between grid points, a limit is tightened on an interval where it is exceeded by more than this much
// of it (the plan check allows 1e-6).
constexpr double kBetweenTolerance = 1e-7;
constexpr int kMaxPasses = 12;
constexpr int kLinearisations = 6;  // successive linearisations of friction for one controllable set

double sq(double v) { return v * v; }

// ---------------------------------------------------------------------------------------------------
// The robot's limits and friction, and what the path gives at one grid point.

// A joint's drive as its limit uses it (model/drive.hpp): the motor torque
//   tau_m = J_m N qdd + b_m N qd + c_m tanh(qd / s) + e tau,   e = 1 / k: 1 / (N eta) where the motor drives the
//   load, eta / N where the load drives back (away from rest; 1 / N at rest, the switch smoothed between),
// held to |tau_m| <= T(N |qd|), the peak torque-speed curve. The motor speed limit is a joint velocity limit.
struct DriveLimit {
    const DriveParameters* d = nullptr;     // none
    double jn = 0.0, bn = 0.0, cm = 0.0;     // J_m N [kg m^2], b_m N [N m s/rad], c_m [N m]
    double e_motoring = 0.0, e_back = 0.0, e_rest = 0.0;  // 1 / (N eta), eta / N, 1 / N [1]
    double stall = 0.0;                      // T(0) [N m]: the scale of its rows' rounding tolerance
};

struct Limits {
    bool torque = false, velocity = false, acceleration = false;
    Vec2 tmax = Vec2::Zero(), vmax = Vec2::Zero(), amax = Vec2::Zero();  // vmax: joint and motor speed limits
    Vec2 fv = Vec2::Zero(), fc = Vec2::Zero();  // joint friction, counted where torque or a drive is limited
    double inv_eps = 0.0, smoothing = 0.0;      // 1 / s, s the Coulomb smoothing [rad/s]
    DriveLimit drive[2];
    bool drives() const { return drive[0].d != nullptr; }
    bool coulomb(int j) const { return fc[j] != 0.0 || drive[j].cm != 0.0; }
    bool coulomb() const { return coulomb(0) || coulomb(1); }
    bool friction(int j) const { return fv[j] != 0.0 || fc[j] != 0.0; }
};

Limits limits_of(const RobotModel& model) {
    const RobotParameters& p = model.parameters();
    Limits l;
    if (p.max_torque) l.torque = true, l.tmax = *p.max_torque;
    if (p.max_velocity) l.velocity = true, l.vmax = *p.max_velocity;
    if (p.max_acceleration) l.acceleration = true, l.amax = *p.max_acceleration;
    if (model.has_drives())
        for (int j = 0; j < 2; ++j) {
            const DriveParameters& d = model.drive(j);
            DriveLimit& dl = l.drive[j];
            dl.d = &d;
            dl.jn = d.rotor_inertia * d.gear_ratio;
            dl.bn = d.viscous * d.gear_ratio;
            dl.cm = d.coulomb;
            dl.e_motoring = 1.0 / (d.gear_ratio * d.efficiency);
            dl.e_back = d.efficiency / d.gear_ratio;
            dl.e_rest = 1.0 / d.gear_ratio;
            dl.stall = peak_torque(d, 0.0);
            const double motor_cap = d.max_speed / d.gear_ratio;
            l.vmax[j] = l.velocity ? std::min(l.vmax[j], motor_cap) : motor_cap;
        }
    if (l.drives()) l.velocity = true;
    if ((l.torque || l.drives()) && !model.frictionless()) {
        l.fv = model.friction().viscous;
        l.fc = model.friction().coulomb;
    }
    l.smoothing = model.friction().coulomb_smoothing;
    l.inv_eps = 1.0 / l.smoothing;
    return l;
}

// tau = a u + b x + c + f(dq sqrt(x)) at one point of the path.
struct PointData {
    Vec2 dq, ddq;  // q', q''
    Vec2 a, b, c;  // M q', M q'' + b(q, q'), g(q)
};

PointData point_data(const RobotModel& model, const JointPathPoint& p) {
    PointData d;
    d.dq = p.dq;
    d.ddq = p.ddq;
    const Mat2 m = mass_matrix(model, p.q);
    d.a = m * p.dq;
    d.b = m * p.ddq + coriolis_vector(model, p.q, p.dq);
    d.c = gravity_torque(model, p.q);
    return d;
}

// How much each limit is tightened on one interval (1: not at all), by index: torque of joint j on the
// upper (side 0) or lower side 2 j + side, acceleration 4 + 2 j + side, velocity 8 + j, motor torque
// 10 + 2 j + side.
struct Factors {
    static constexpr int kCount = 14;
    static int torque(int j, int side) { return 2 * j + side; }
    static int accel(int j, int side) { return 4 + 2 * j + side; }
    static int velocity(int j) { return 8 + j; }
    static int motor(int j, int side) { return 10 + 2 * j + side; }
    double f[kCount] = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
    double smallest() const { return *std::min_element(f, f + kCount); }
};

// ---------------------------------------------------------------------------------------------------
// One interval's limits as rows in (x, y) = (sd^2 at its start, sd^2 at its end), u = (y - x) / (2 delta):
//   G = k (y - x) + p x + q y + r + fx(x) + fy(y) <= 0,
// fx, fy the terms of a joint's speed qd = q'_j sqrt(z) at the start or end (SpeedTerm).

// cv qd + cc tanh(qd / eps) - scale T(N |qd|): friction (joint and motor), and for a motor torque limit its
// torque-speed curve T (scale: how much the limit is tightened, 1 not at all).
struct SpeedTerm {
    int joint = -1;  // -1: none
    double cv = 0.0, cc = 0.0;
    const DriveParameters* curve = nullptr;
    double scale = 0.0;
};

double speed_term(const SpeedTerm& f, double qd, double th) {
    double v = f.cv * qd + f.cc * th;
    if (f.curve) v -= f.scale * peak_torque(*f.curve, f.curve->gear_ratio * qd);
    return v;
}

// d/dz of the term at z for q'_j = dj (for z near 0, the chord to z_chord).
double speed_slope(const SpeedTerm& f, double dj, double z, double z_chord, double inv_eps) {
    if (f.joint < 0 || dj == 0.0) return 0.0;
    auto term = [&](double zz) {
        const double qd = dj * std::sqrt(zz);
        return speed_term(f, qd, std::tanh(qd * inv_eps));
    };
    if (!(z > 1e-9 * z_chord)) return (term(z_chord) - term(0.0)) / z_chord;
    const double w = std::sqrt(z), th = std::tanh(dj * w * inv_eps);
    double dqd = f.cv + f.cc * inv_eps * (1.0 - th * th);  // d/dqd
    if (f.curve) dqd -= f.scale * peak_torque_slope(*f.curve, f.curve->gear_ratio * dj * w) * f.curve->gear_ratio * (dj > 0.0 ? 1.0 : -1.0);
    return dj * dqd / (2.0 * w);
}

struct Row {
    double k = 0.0, p = 0.0, q = 0.0, r = 0.0;
    double tol = 0.0;  // the excess accepted (rounding)
    SpeedTerm fx, fy;
};

// qd_j and tanh(qd_j / eps) at one end of an interval for one z.
struct EndValues {
    double qd[2] = {0.0, 0.0}, th[2] = {0.0, 0.0};
};

double speed_term(const SpeedTerm& f, const EndValues& e) {
    return f.joint < 0 ? 0.0 : speed_term(f, e.qd[f.joint], e.th[f.joint]);
}

// 2 joints x 2 sides x (2 ends x (own + cross) x (joint torque + 2 motor torque) + 2 ends acceleration)
constexpr int kMaxRows = 56;

struct IntervalRows {
    std::array<Row, kMaxRows> row;
    int n = 0;
    double d0[2] = {0.0, 0.0}, d1[2] = {0.0, 0.0};  // q' at the start and at the end
    double inv_eps = 0.0;
    bool coulomb = false;
    bool friction = false;  // some row has a friction term
    double x_cap = kInf, y_cap = kInf;  // the velocity limits
    double delta = 0.0;

    EndValues values(const double d[2], double z) const {
        EndValues e;
        const double w = std::sqrt(std::max(z, 0.0));
        for (int j = 0; j < 2; ++j) {
            e.qd[j] = d[j] * w;
            e.th[j] = coulomb ? std::tanh(e.qd[j] * inv_eps) : 0.0;
        }
        return e;
    }
    // d/dz of a speed term at z (for z near 0, the chord to z_chord).
    double slope(const SpeedTerm& f, const double d[2], double z, double z_chord) const {
        return f.joint < 0 ? 0.0 : speed_slope(f, d[f.joint], z, z_chord, inv_eps);
    }
};

// The torque-like limits of joint j at one point of the path, on one side sigma (+1: the upper limit, -1:
// the lower), each as  alpha u + beta z + gamma + speed(qd) <= 0  (z = sd^2, u = sdd, qd = q'_j sqrt(z)):
//   the joint torque   sigma tau - t <= 0,  tau = a u + b z + c + F_v qd + F_c tanh(qd / eps);
//   the motor torque   sigma tau_m - T(N |qd|) <= 0,  tau_m = J_m N (q' u + q'' z) + b_m N qd + c_m tanh(qd / eps) + e tau.
// The gear's e switches with the sign of tau qd. On the side of the motion (sigma q' > 0: the motor driving
// the way the joint moves) |tau_m| <= T is the pair of rows with e = 1 / (N eta) and e = eta / N: exact away
// from rest and stricter than the smoothed switch near it (tau_m is linear in e; both ends hold). On the
// other side (braking) it is the one row of the back-driven e = eta / N where the joint is known to move
// (`at_speed`: |qd| beyond 16 s, where tanh(qd / s) is 1 to 1e-13), else of e = 1 / N; either is exact when
// the load drives back there and stricter when it does not. Where q'_j = 0 the joint rests: e = 1 / N.
struct TorqueForm {
    double alpha = 0.0, beta = 0.0, gamma = 0.0;
    SpeedTerm speed;
    double tol = 0.0;  // the rounding accepted [N m]
    int factor = 0;    // the Factors index that tightens it
};
constexpr int kMaxForms = 3;  // one joint torque + two motor torque rows

int torque_forms(const Limits& lim, const PointData& p, int j, int side, bool at_speed, const Factors& f, TorqueForm* out) {
    const double sigma = side == 0 ? 1.0 : -1.0;
    int n = 0;
    if (lim.torque) {
        TorqueForm& t = out[n++];
        t.alpha = sigma * p.a[j];
        t.beta = sigma * p.b[j];
        t.gamma = sigma * p.c[j] - lim.tmax[j] * f.f[Factors::torque(j, side)];
        t.speed = {lim.friction(j) ? j : -1, sigma * lim.fv[j], sigma * lim.fc[j], nullptr, 0.0};
        t.tol = kRowTolerance * lim.tmax[j];
        t.factor = Factors::torque(j, side);
    }
    const DriveLimit& dl = lim.drive[j];
    if (dl.d) {
        double e[2];
        int ne = 0;
        if (p.dq[j] == 0.0) e[ne++] = dl.e_rest;
        else if (sigma * p.dq[j] > 0.0) e[ne++] = dl.e_motoring, e[ne++] = dl.e_back;
        else e[ne++] = at_speed ? dl.e_back : dl.e_rest;
        for (int k = 0; k < ne; ++k) {
            TorqueForm& t = out[n++];
            t.alpha = sigma * (dl.jn * p.dq[j] + e[k] * p.a[j]);
            t.beta = sigma * (dl.jn * p.ddq[j] + e[k] * p.b[j]);
            t.gamma = sigma * e[k] * p.c[j];
            t.speed = {j, sigma * (dl.bn + e[k] * lim.fv[j]), sigma * (dl.cm + e[k] * lim.fc[j]), dl.d,
                       f.f[Factors::motor(j, side)]};
            t.tol = kRowTolerance * dl.stall;
            t.factor = Factors::motor(j, side);
        }
    }
    return n;
}

// The Coulomb term at the other end's speed is needed where it changes quickly within the interval
// (`quick`: a joint reversing, or leaving or coming to rest, faster than the check between grid points
// resolves): the torque between the grid points is then bounded by the worse of the two ends' Coulomb
// friction. Next to a rest point, only on the side that friction pushes towards (on the other side the
// change happens at the rest point itself).
bool needs_cross(bool coulomb, double sigma, double d0, double d1, bool rest_start, bool rest_end, bool quick) {
    if (!quick || !coulomb) return false;
    if (rest_start && sigma * d1 < 0.0) return false;
    if (rest_end && sigma * d0 < 0.0) return false;
    return true;
}

// at_speed0, at_speed1: the joints (bits) known to move at the interval's start and end (torque_forms).
void build_rows(const Limits& lim, const PointData& s, const PointData& e, double delta, const Factors& f,
                bool rest_start, bool rest_end, unsigned quick, unsigned at_speed0, unsigned at_speed1, IntervalRows& ir) {
    ir.n = 0;
    ir.delta = delta;
    ir.inv_eps = lim.inv_eps;
    ir.coulomb = lim.coulomb();
    ir.friction = false;
    for (int j = 0; j < 2; ++j) ir.d0[j] = s.dq[j], ir.d1[j] = e.dq[j];
    const double h = 1.0 / (2.0 * delta);
    auto add = [&](const Row& r) {
        ir.row[ir.n++] = r;
        if (r.fx.joint >= 0 || r.fy.joint >= 0) ir.friction = true;
    };
    TorqueForm forms[kMaxForms];
    for (int j = 0; j < 2; ++j)
        for (int side = 0; side < 2; ++side) {
            const double sigma = side == 0 ? 1.0 : -1.0;
            const bool quick_j = (quick & (1u << j)) != 0;
            // The start's rows and the end's, then their cross rows where Coulomb friction changes quickly.
            Row cross[2 * kMaxForms];
            int n_cross = 0;
            for (int end = 0; end < 2; ++end) {
                const PointData& p = end == 0 ? s : e;
                const int nf = torque_forms(lim, p, j, side, ((end == 0 ? at_speed0 : at_speed1) >> j) & 1u, f, forms);
                for (int k = 0; k < nf; ++k) {
                    const TorqueForm& t = forms[k];
                    Row r{t.alpha * h, end == 0 ? t.beta : 0.0, end == 0 ? 0.0 : t.beta, t.gamma, t.tol, {}, {}};
                    (end == 0 ? r.fx : r.fy) = t.speed;
                    add(r);
                    if (needs_cross(t.speed.cc != 0.0, sigma, s.dq[j], e.dq[j], rest_start, rest_end, quick_j)) {
                        SpeedTerm own = t.speed;  // viscous and curve at its own end, Coulomb at the other's
                        own.cc = 0.0;
                        if (own.cv == 0.0 && !own.curve) own.joint = -1;
                        (end == 0 ? r.fx : r.fy) = own;
                        (end == 0 ? r.fy : r.fx) = SpeedTerm{j, 0.0, t.speed.cc, nullptr, 0.0};
                        cross[n_cross++] = r;
                    }
                }
            }
            for (int k = 0; k < n_cross; ++k) add(cross[k]);
        }
    if (lim.acceleration)
        for (int j = 0; j < 2; ++j)
            for (int side = 0; side < 2; ++side) {
                const double sigma = side == 0 ? 1.0 : -1.0;
                const double am = lim.amax[j] * f.f[Factors::accel(j, side)], tol = kRowTolerance * lim.amax[j];
                add(Row{sigma * s.dq[j] * h, sigma * s.ddq[j], 0.0, -am, tol, {}, {}});
                add(Row{sigma * e.dq[j] * h, 0.0, sigma * e.ddq[j], -am, tol, {}, {}});
            }
    ir.x_cap = ir.y_cap = kInf;
    if (lim.velocity)
        for (int j = 0; j < 2; ++j) {
            const double v = lim.vmax[j] * f.f[Factors::velocity(j)];
            if (s.dq[j] != 0.0) ir.x_cap = std::min(ir.x_cap, sq(v / s.dq[j]));
            if (e.dq[j] != 0.0) ir.y_cap = std::min(ir.y_cap, sq(v / e.dq[j]));
        }
}

// ---------------------------------------------------------------------------------------------------
// The exact feasible y for a fixed x: each row is then g(y) = c1 y + c0 + fy(y), and its friction part
// is concave in y (where it pushes along the row's sense of motion) or convex, so the y <= y0 where
// g(y) <= 0 form [0, r1] (concave) or [r1, r2] (convex) below a y0 where g > 0.

struct RowInY {
    double x, k, q, base;  // g(y) = k (y - x) + q y + base + fy(y)
    double cv = 0.0, cc = 0.0, d = 0.0, inv_eps = 0.0;
    // A torque-speed curve term -scale T(N |qd|) (root_below_curve takes it piece by piece; the other
    // functions here take rows without it).
    const DriveParameters* curve = nullptr;
    double scale = 0.0;
    bool linear() const { return d == 0.0 || (cv == 0.0 && cc == 0.0); }
    bool concave() const { return (cv != 0.0 ? cv : cc) * d > 0.0; }
    double value(double y) const {
        double g = k * (y - x) + q * y + base;
        if (!linear() || curve) {
            const double qd = d * std::sqrt(y);
            g += cv * qd + cc * std::tanh(qd * inv_eps);
            if (curve) g -= scale * peak_torque(*curve, curve->gear_ratio * qd);
        }
        return g;
    }
    double slope(double y) const {
        if (linear()) return k + q;
        if (!(y > 0.0)) return d * (cv + cc * inv_eps) > 0.0 ? kInf : -kInf;
        const double w = std::sqrt(y), th = std::tanh(d * w * inv_eps);
        return k + q + d * (cv + cc * inv_eps * (1.0 - th * th)) / (2.0 * w);
    }
};

// The largest y in [0, y0] with g(y) <= tol, where g(y0) > tol; -1 when there is none.
double root_below(const RowInY& g, double y0, double g0, double tol) {
    if (g.linear()) {
        const double c1 = g.k + g.q;
        if (!(c1 > 0.0)) return -1.0;
        double y = y0 - g0 / c1;
        for (int i = 0; i < 8 && y >= 0.0 && g.value(y) > tol; ++i) y -= std::max(std::abs(y), 1e-300) * 4e-16 * (1 << i);
        if (y < 0.0) return g.value(0.0) <= tol ? 0.0 : -1.0;
        return y;
    }
    double a = -1.0, c = y0;  // a: where g <= tol (when >= 0), c: where g > tol
    if (g.concave()) {
        if (g.value(0.0) > tol) return -1.0;
        a = 0.0;
    } else if (!(g.slope(y0) > 0.0)) {
        return -1.0;  // convex and falling towards y0: higher still below it
    }
    double y = y0, gy = g0;
    for (int it = 0; it < 200; ++it) {
        const double s = g.slope(y);
        double next = (s > 0.0 && std::isfinite(s)) ? y - gy / s : std::numeric_limits<double>::quiet_NaN();
        if (a >= 0.0) {
            if (!(next > a && next < c)) next = 0.5 * (a + c);
        } else if (!(next < c)) {
            next = 0.5 * c;
        }
        if (next < 0.0) next = 0.0;
        const double gn = g.value(next);
        if (gn <= tol) {
            if (gn >= -tol) return next;
            a = next;
            y = next;
        } else {
            c = next;
            y = next;
            if (a < 0.0 && !(g.slope(next) > 0.0)) {
                // Convex and still above the level left of its minimum: the minimum lies in (next, c_old).
                double lo = next, hi = y0;
                for (int i = 0; i < 200 && hi - lo > 1e-16 * hi; ++i) {
                    const double mid = 0.5 * (lo + hi);
                    (g.slope(mid) > 0.0 ? hi : lo) = mid;
                }
                if (g.value(hi) > tol) return -1.0;
                a = hi;
                c = y0;
                y = a;
            }
        }
        gy = g.value(y);
        if (a >= 0.0 && c - a <= 4e-16 * c) return a;
    }
    return a;
}

// The same for a row with a torque-speed curve: the curve is linear in the motor speed N |d| sqrt(y) on each
// piece of its table, so on each piece the row is one of the kind above (its Coulomb term constant where
// tanh is 1 over the whole piece); from the piece of y0 downwards.
double root_below_curve(const RowInY& g, double y0, double g0, double tol) {
    const DriveParameters& dr = *g.curve;
    const std::vector<TorqueSpeedPoint>& table = dr.torque_speed;
    const double wy = dr.gear_ratio * std::abs(g.d), sign = g.d > 0.0 ? 1.0 : -1.0;  // w_m = wy sqrt(y)
    double hi = y0, g_hi = g0;
    // The piece just below y0's motor speed: table[i - 1].speed < w <= table[i].speed (i = 0: below the first).
    size_t i = 0;
    const double w0 = wy * std::sqrt(y0);
    while (i < table.size() && table[i].speed < w0) ++i;
    for (;; --i) {
        double w_lo = 0.0, t_lo = table.front().torque, m = 0.0;
        if (i > 0) {
            w_lo = table[i - 1].speed, t_lo = table[i - 1].torque;
            if (i < table.size()) m = (table[i].torque - t_lo) / (table[i].speed - w_lo);
        }
        const double y_lo = sq(w_lo / wy);
        RowInY piece = g;
        piece.curve = nullptr;
        piece.base -= g.scale * (t_lo - m * w_lo);  // -scale T = -scale (t_lo - m w_lo) - scale m N sgn(d) qd
        piece.cv -= g.scale * m * dr.gear_ratio * sign;
        if (piece.cc != 0.0 && std::abs(g.d) * std::sqrt(y_lo) * g.inv_eps >= 20.0) {
            piece.base += piece.cc * sign;  // tanh(qd / eps) = sgn(d) on the whole piece
            piece.cc = 0.0;
        }
        double r;
        if (piece.cv * piece.cc < 0.0) {
            // Friction and curve bend opposite ways: the first point from hi down where the row holds, by
            // samples, then bisection.
            r = -1.0;
            double above = hi;
            for (int k = 1; k <= 64; ++k) {
                const double y = hi - (hi - y_lo) * k / 64.0;
                if (piece.value(y) <= tol) {
                    double lo = y;
                    for (int it = 0; it < 100 && above - lo > 1e-16 * above; ++it) {
                        const double mid = 0.5 * (lo + above);
                        (piece.value(mid) <= tol ? lo : above) = mid;
                    }
                    r = lo;
                    break;
                }
                above = y;
            }
        } else {
            r = root_below(piece, hi, g_hi, tol);
        }
        if (r >= y_lo && r >= 0.0) return r;
        if (i == 0 || !(y_lo > 0.0)) return -1.0;
        hi = y_lo;
        g_hi = g.value(hi);
        if (g_hi <= tol) return hi;
    }
}

// The largest y in [lo, hi] (and below the velocity limit) at which every row holds with x fixed;
// -1 when there is none.
double largest_y(const IntervalRows& ir, double x, double lo, double hi) {
    hi = std::min(hi, ir.y_cap);
    if (hi < lo) {
        if (hi < lo * (1.0 - 1e-12)) return -1.0;
        lo = hi;
    }
    const EndValues ex = ir.values(ir.d0, x);
    double base[kMaxRows];
    for (int k = 0; k < ir.n; ++k) base[k] = ir.row[k].p * x + ir.row[k].r + speed_term(ir.row[k].fx, ex);
    double y = hi;
    for (int round = 0; round < 4 * kMaxRows; ++round) {
        const EndValues ey = ir.values(ir.d1, y);
        int worst = -1;
        double most = 0.0, g_worst = 0.0;
        for (int k = 0; k < ir.n; ++k) {
            const Row& r = ir.row[k];
            const double g = r.k * (y - x) + r.q * y + base[k] + speed_term(r.fy, ey);
            if (!(g > r.tol)) continue;
            const double step = g / std::max(std::abs(r.k + r.q), 1e-300);  // how far down it asks, roughly
            if (worst < 0 || step > most) worst = k, most = step, g_worst = g;
        }
        if (worst < 0) return y;
        const Row& r = ir.row[worst];
        RowInY g{x, r.k, r.q, base[worst]};
        if (r.fy.joint >= 0) {
            g.d = ir.d1[r.fy.joint];
            if (g.d == 0.0) {
                g.base += speed_term(r.fy, 0.0, 0.0);  // the joint rests at the end: its speed term is constant
            } else {
                g.cv = r.fy.cv, g.cc = r.fy.cc, g.inv_eps = ir.inv_eps;
                g.curve = r.fy.curve, g.scale = r.fy.scale;
            }
        }
        y = g.curve ? root_below_curve(g, y, g_worst, r.tol) : root_below(g, y, g_worst, r.tol);
        if (y < lo) return y >= 0.0 && y >= lo - 1e-12 * lo ? lo : -1.0;
    }
    return -1.0;
}

// ---------------------------------------------------------------------------------------------------
// The same rows linearised in friction around a point, as constraints alpha u + beta x <= gamma: the
// controllable set's bounds are those of a small linear program in (u, x), solved by pairing every
// lower bound on u with every upper bound, and re-linearised at its solution until it settles.

struct Linear {
    double alpha, beta, gamma;
};

template <int Capacity>
struct LinearSet {
    Linear c[Capacity];
    int n = 0;
    void add(double alpha, double beta, double gamma) { c[n++] = {alpha, beta, gamma}; }
};

struct Interval {
    double lo, hi;
    bool empty() const { return !(lo <= hi); }
};

// The x for which some u satisfies every constraint.
template <int Capacity>
Interval feasible_x(const LinearSet<Capacity>& pc) {
    Interval x{0.0, kInf};
    double lo_p[Capacity], lo_r[Capacity], hi_p[Capacity], hi_r[Capacity];
    int n_lo = 0, n_hi = 0;
    for (int k = 0; k < pc.n; ++k) {
        const Linear& a = pc.c[k];
        if (a.alpha < 0.0) {
            lo_p[n_lo] = a.gamma / a.alpha;
            lo_r[n_lo++] = -a.beta / a.alpha;
        } else if (a.alpha > 0.0) {
            hi_p[n_hi] = a.gamma / a.alpha;
            hi_r[n_hi++] = -a.beta / a.alpha;
        } else if (a.beta > 0.0) {
            x.hi = std::min(x.hi, a.gamma / a.beta);
        } else if (a.beta < 0.0) {
            x.lo = std::max(x.lo, a.gamma / a.beta);
        } else if (a.gamma < 0.0) {
            return {1.0, 0.0};
        }
    }
    for (int k = 0; k < n_lo; ++k)
        for (int l = 0; l < n_hi; ++l) {
            const double slope = lo_r[k] - hi_r[l], rhs = hi_p[l] - lo_p[k];
            if (slope > 0.0) x.hi = std::min(x.hi, rhs / slope);
            else if (slope < 0.0) x.lo = std::max(x.lo, rhs / slope);
            else if (rhs < 0.0) return {1.0, 0.0};
        }
    return x;
}

// The admissible u at a given x: [max of lower bounds, min of upper bounds].
template <int Capacity>
Interval feasible_u(const LinearSet<Capacity>& pc, double x) {
    Interval u{-kInf, kInf};
    for (int k = 0; k < pc.n; ++k) {
        const Linear& a = pc.c[k];
        const double bound = a.gamma - a.beta * x;
        if (a.alpha > 0.0) u.hi = std::min(u.hi, bound / a.alpha);
        else if (a.alpha < 0.0) u.lo = std::max(u.lo, bound / a.alpha);
    }
    return u;
}

using IntervalLp = LinearSet<kMaxRows + 6>;

// The rows linearised in friction at (xg, yg), with y = x + 2 delta u within `next`.
void linearise(const IntervalRows& ir, double xg, double yg, const Interval& next, double z_chord, IntervalLp& lp) {
    lp.n = 0;
    const double two_delta = 2.0 * ir.delta;
    const EndValues ex = ir.values(ir.d0, xg), ey = ir.values(ir.d1, yg);
    for (int k = 0; k < ir.n; ++k) {
        const Row& r = ir.row[k];
        const double fx = speed_term(r.fx, ex), fy = speed_term(r.fy, ey);
        const double sx = ir.slope(r.fx, ir.d0, xg, z_chord), sy = ir.slope(r.fy, ir.d1, yg, z_chord);
        lp.add(two_delta * (r.k + r.q + sy), r.p + r.q + sx + sy, -(r.r + fx - sx * xg + fy - sy * yg));
    }
    lp.add(two_delta, 1.0, std::min(next.hi, ir.y_cap));
    lp.add(-two_delta, -1.0, -std::max(next.lo, 0.0));
    if (std::isfinite(ir.x_cap)) lp.add(0.0, 1.0, ir.x_cap);
    lp.add(0.0, -1.0, 0.0);
}

// The controllable set K_i of interval i from K_{i+1} = next: the x from which some u reaches next
// with every limit held at both ends.
// `guess`: where the top of K_i is expected.
Interval controllable(const IntervalRows& ir, const Interval& next, double guess) {
    const double z_chord = std::max({next.hi, guess, 1e-12});
    const double two_delta = 2.0 * ir.delta;
    IntervalLp lp;
    Interval k{1.0, 0.0};
    double xg = std::min(guess, ir.x_cap), yg = std::clamp(guess, next.lo, std::min(next.hi, ir.y_cap));
    for (int it = 0; it < kLinearisations; ++it) {
        linearise(ir, xg, yg, next, z_chord, lp);
        const Interval xs = feasible_x(lp);
        if (xs.empty()) {
            if (it == 0 && xg > next.lo) {  // try from the slow end
                xg = yg = std::max(next.lo, 0.0);
                continue;
            }
            break;
        }
        const Interval us = feasible_u(lp, xs.hi);
        const double y = std::clamp(xs.hi + two_delta * 0.5 * (us.lo + us.hi), std::max(next.lo, 0.0), next.hi);
        // Without friction in any row the program is exact at once; with it, once the top lies within 1e-7
        // of where friction was linearised (the tangent's error is then ~1e-14 of it).
        const bool settled = !ir.friction || (std::abs(xs.hi - xg) <= 1e-7 * xs.hi && std::abs(y - yg) <= 1e-7 * std::max(y, xs.hi));
        k = xs;
        xg = xs.hi;
        yg = std::isfinite(y) ? y : yg;
        if (settled) break;
    }
    if (k.empty() || !std::isfinite(k.hi)) return k.empty() ? k : Interval{k.lo, k.hi};
    // The top exactly: some y in next must be reachable from it. Where rounding puts the program's top a
    // hair outside, backing off by 1e-14 .. 1e-8 of it finds the exact one; else bisection.
    if (largest_y(ir, k.hi, next.lo, next.hi) < 0.0) {
        double lo = k.lo, hi = k.hi;
        for (double back : {1e-14, 1e-12, 1e-10, 1e-8}) {
            const double x = k.hi * (1.0 - back);
            if (x < k.lo) break;
            if (largest_y(ir, x, next.lo, next.hi) >= 0.0) {
                lo = x;
                break;
            }
            hi = x;
        }
        if (lo == k.lo && largest_y(ir, lo, next.lo, next.hi) < 0.0) {
            // Neither end is feasible exactly: look for a feasible point in between.
            bool found = false;
            for (int i = 1; i < 64 && !found; ++i) {
                const double x = k.lo + (k.hi - k.lo) * (1.0 - std::ldexp(1.0, -i));
                if (largest_y(ir, x, next.lo, next.hi) >= 0.0) lo = x, found = true;
            }
            if (!found) return {1.0, 0.0};
        }
        for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
            const double mid = 0.5 * (lo + hi);
            (largest_y(ir, mid, next.lo, next.hi) >= 0.0 ? lo : hi) = mid;
        }
        k.hi = lo;
    }
    // The bottom, where it is above 0 (an end or inner speed to reach): linearised there, then exactly.
    if (k.lo > 0.0) {
        for (int it = 0; it < kLinearisations; ++it) {
            const Interval us = feasible_u(lp, k.lo);
            const double y = std::clamp(k.lo + two_delta * 0.5 * (us.lo + us.hi), std::max(next.lo, 0.0), next.hi);
            linearise(ir, k.lo, std::isfinite(y) ? y : next.lo, next, z_chord, lp);
            const Interval xs = feasible_x(lp);
            if (xs.empty()) break;
            const bool settled = std::abs(xs.lo - k.lo) <= 1e-13 * k.lo;
            k.lo = std::min(xs.lo, k.hi);
            if (settled) break;
        }
        if (largest_y(ir, k.lo, next.lo, next.hi) < 0.0) {
            double lo = k.lo, hi = k.hi;  // hi is feasible
            for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
                const double mid = 0.5 * (lo + hi);
                (largest_y(ir, mid, next.lo, next.hi) >= 0.0 ? hi : lo) = mid;
            }
            k.lo = hi;
        }
    }
    return k;
}

// The largest x at one point at which the torque and acceleration limits leave some u (friction
// linearised and re-linearised): the maximum velocity curve, for the phase plane.
double dynamic_limit(const Limits& lim, const PointData& p, unsigned at_speed, double guess) {
    LinearSet<4 * kMaxForms + 5> lp;
    TorqueForm forms[kMaxForms];
    double xg = std::max(guess, 1e-12), hi = kInf;
    bool friction = false;
    for (int it = 0; it < kLinearisations; ++it) {
        lp.n = 0;
        for (int j = 0; j < 2; ++j)
            for (int side = 0; side < 2; ++side) {
                const int nf = torque_forms(lim, p, j, side, (at_speed >> j) & 1u, Factors{}, forms);
                for (int k = 0; k < nf; ++k) {
                    const TorqueForm& t = forms[k];
                    double f = 0.0, fs = 0.0;
                    if (t.speed.joint >= 0 && p.dq[j] != 0.0) {
                        const double qd = p.dq[j] * std::sqrt(xg);
                        f = speed_term(t.speed, qd, std::tanh(qd * lim.inv_eps));
                        fs = speed_slope(t.speed, p.dq[j], xg, xg, lim.inv_eps);
                        friction = true;
                    } else if (t.speed.joint >= 0) {
                        f = speed_term(t.speed, 0.0, 0.0);
                    }
                    lp.add(t.alpha, t.beta + fs, -(t.gamma + f - fs * xg));
                }
            }
        if (lim.acceleration)
            for (int j = 0; j < 2; ++j)
                for (double sigma : {1.0, -1.0}) lp.add(sigma * p.dq[j], sigma * p.ddq[j], lim.amax[j]);
        lp.add(0.0, -1.0, 0.0);
        const Interval xs = feasible_x(lp);
        if (xs.empty() || !std::isfinite(xs.hi)) return xs.empty() ? 0.0 : kInf;
        const bool settled = !friction ? true : std::abs(xs.hi - hi) <= 1e-9 * xs.hi;
        hi = xs.hi;
        if (settled) break;
        xg = std::max(hi, 1e-12);
    }
    return hi;
}

// The limit a motion sample uses most: the largest |value| / limit over torque, velocity and
// acceleration (in that order on ties), and which.
BindingLimit most_used_limit(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
    const RobotParameters& p = model.parameters();
    double ratio = -1.0;
    BindingLimit limit;
    auto consider = [&](const std::optional<Vec2>& l, const Vec2& value, LimitKind kind) {
        if (!l) return;
        for (int j = 0; j < 2; ++j) {
            const double r = std::abs(value[j]) / (*l)[j];
            if (r > ratio) ratio = r, limit = {kind, j};
        }
    };
    if (p.max_torque) consider(p.max_torque, inverse_dynamics(model, q, qd, qdd), LimitKind::torque);
    consider(p.max_velocity, qd, LimitKind::velocity);
    consider(p.max_acceleration, qdd, LimitKind::acceleration);
    if (model.has_drives()) {
        const Vec2 tau_m = motor_torques(model, q, qd, qdd);
        for (int j = 0; j < 2; ++j) {
            const DriveParameters& d = model.drive(j);
            const double w = motor_speed(d, qd[j]), curve = peak_torque(d, w);
            const double rt = curve > 0.0 ? std::abs(tau_m[j]) / curve : kInf, rw = std::abs(w) / d.max_speed;
            if (rt > ratio) ratio = rt, limit = {LimitKind::motor_torque, j};
            if (rw > ratio) ratio = rw, limit = {LimitKind::motor_speed, j};
        }
    }
    return limit;
}

// The largest value of samples f(theta_k) of a smooth function on [0, 1]: the samples and the vertices
// of the parabolas through each three neighbours that bend down between them.
double estimated_maximum(const double* theta, const double* f, int n) {
    double best = -kInf;
    for (int k = 0; k < n; ++k) best = std::max(best, f[k]);
    for (int k = 1; k + 1 < n; ++k) {
        const double x0 = theta[k - 1], x1 = theta[k], x2 = theta[k + 1];
        const double d01 = (f[k] - f[k - 1]) / (x1 - x0), d12 = (f[k + 1] - f[k]) / (x2 - x1);
        const double curvature = (d12 - d01) / (x2 - x0);
        if (!(curvature < 0.0)) continue;
        const double vertex = 0.5 * (x0 + x1) - d01 / (2.0 * curvature);
        if (!(vertex >= x0 && vertex <= x2)) continue;
        best = std::max(best, f[k] + d01 * (vertex - x1) + curvature * (vertex - x0) * (vertex - x1));
    }
    return best;
}

// ---------------------------------------------------------------------------------------------------

class Solver {
public:
    Solver(const RobotModel& model, const JointPath& path, double length, const TimeOptimalOptions& options);

    std::vector<double> s, x, u, t;
    std::vector<Interval> k;
    std::vector<Vec2> q;             // at the grid points
    std::vector<PointData> right;    // each grid point from the right (the start of interval i)
    const PointData& left(size_t i) const {  // and from the left (the end of interval i - 1)
        return left_slot_[i] < 0 ? right[i] : left_[static_cast<size_t>(left_slot_[i])];
    }
    double smallest_factor = 1.0;
    int passes = 0;
    Limits lim;
    // Per grid point, the joints (bits) whose speed in the last solution was beyond 16 s, where a drive's
    // braking rows take the back-driven efficiency (torque_forms): none at first. A faster solution only
    // raises speeds, and the check between grid points (which includes them) holds the true model.
    std::vector<unsigned> at_speed;

    /// Solve passes until every limit holds between grid points (or kMaxPasses), at most `most` of them
    /// in this call; a later call goes on from there.
    void run(int most = kMaxPasses);
    /// The grid before the points towards rest were added, each interval split where a motor's curve
    /// changes along it in the solution by more than kCurveStep of its value (u is constant on an interval,
    /// so where the available torque falls with speed it holds the interval to its worse end: a loss of
    /// the first order in that change); the grid itself when nothing is split.
    std::vector<double> refined_grid() const;
    size_t base_size() const { return base_.size(); }

private:
    void backward();
    void forward();
    bool tighten();  // true where some limit was exceeded between grid points (and is now tightened)
    bool resolve_coulomb();  // true where the Coulomb bound of an interval was dropped
    bool resolve_efficiency();  // true where a drive's braking rows now take the back-driven efficiency
    void rows_of(size_t i, IntervalRows& ir) const {
        build_rows(lim, right[i], left(i + 1), s[i + 1] - s[i], factors_.empty() ? kNoFactors : factors_[i], rest_[i], rest_[i + 1],
                   quick_[i], at_speed[i], at_speed[i + 1], ir);
    }

    std::string where(double at) const {
        return describe_ ? describe_(at) : "s = " + format_significant(at);
    }
    std::string speed(double at, double x) const {  // a path speed sqrt(x) at s = at
        return speed_ ? speed_(at, std::sqrt(x)) : format_significant(std::sqrt(x));
    }

    // The motor torque over the curve at the point of interval i where joint j's motor speed passes the
    // curve's point of speed w (between theta0 and theta1 of the interval, where it is below and above):
    // the ratio's corner, which samples miss.
    double curve_corner_ratio(size_t i, int j, double w, double theta0, double theta1) const;

    const RobotModel& model_;
    const JointPath& path_;
    std::vector<double> base_;  // the grid with breakpoints and prescribed speeds, before the rest halvings
    bool settled_ = false;      // the last pass changed nothing
    std::function<std::string(double)> describe_;
    std::function<std::string(double, double)> speed_;
    std::vector<double> pinned_;  // x prescribed at each grid point (NaN: free)
    std::vector<bool> rest_;      // x prescribed 0
    std::vector<PointData> left_;  // at breakpoints only
    std::vector<int> left_slot_;   // where in left_ (-1: the same as right)
    static inline const Factors kNoFactors{};
    std::vector<Factors> factors_;  // per interval, once some limit is lowered (empty: none)
    // Per interval, the joints (bits) whose Coulomb friction may change faster than the check between
    // grid points resolves: all at first, then those where the first solution says so.
    std::vector<unsigned> quick_;
    // Points inside each interval where the limits are checked: theta in (0, 1) of its length.
    std::vector<size_t> sample_begin_;
    std::vector<double> sample_theta_;
    std::vector<PointData> sample_point_;
};

Solver::Solver(const RobotModel& model, const JointPath& path, double length, const TimeOptimalOptions& options)
    : lim(limits_of(model)), model_(model), path_(path), describe_(options.describe_position), speed_(options.describe_speed) {
    // The grid: uniform or given, with points moved onto the breakpoints and the prescribed speeds.
    if (!options.grid_points.empty()) {
        s = options.grid_points;
        if (s.size() < 3 || s.front() != 0.0 || !std::is_sorted(s.begin(), s.end()) ||
            std::adjacent_find(s.begin(), s.end()) != s.end() || std::abs(s.back() - length) > 1e-12 * length)
            throw std::invalid_argument("time-optimal profile: the grid must increase from 0 to the path length");
        s.back() = length;
    } else {
        s.resize(static_cast<size_t>(options.grid) + 1);
        for (size_t i = 0; i < s.size(); ++i) s[i] = length * static_cast<double>(i) / options.grid;
        s.back() = length;
    }
    size_t n = s.size();
    auto nearest_inner = [&](double b) {
        const size_t hi = static_cast<size_t>(std::lower_bound(s.begin(), s.end(), b) - s.begin());
        size_t i = hi;
        if (hi > 0 && (hi >= n || b - s[hi - 1] < s[hi] - b)) i = hi - 1;
        return std::clamp<size_t>(i, 1, n - 2);
    };
    std::vector<bool> breaks(n, false);
    for (double b : options.breakpoints) {
        if (!(b > 0.0 && b < length)) continue;
        const size_t i = nearest_inner(b);
        s[i] = b;
        breaks[i] = true;
    }
    pinned_.assign(n, std::numeric_limits<double>::quiet_NaN());
    pinned_.front() = sq(options.v0);
    pinned_.back() = sq(options.v1);
    for (const auto& [at, speed] : options.speeds) {
        if (!(at > 0.0 && at < length)) continue;
        const size_t i = nearest_inner(at);
        s[i] = at;
        pinned_[i] = sq(speed);
    }
    for (size_t i = 0; i + 1 < n; ++i)
        if (!(s[i + 1] > s[i])) throw std::invalid_argument("time-optimal profile: breakpoints closer than the grid");
    base_ = s;
    // Next to a rest point the speed grows like sqrt(s) and friction sets in within a few microseconds:
    // the intervals there are halved ten times towards it, so that the one whose u must serve both the
    // rest point and the moving arm is short.
    {
        std::vector<double> s2;
        std::vector<bool> b2;
        std::vector<double> p2;
        constexpr int kHalvings = 10;
        for (size_t i = 0; i < n; ++i) {
            if (i > 0 && pinned_[i] == 0.0)
                for (int h = 1; h <= kHalvings; ++h) {
                    s2.push_back(s[i] - (s[i] - s[i - 1]) * std::ldexp(1.0, -h));
                    b2.push_back(false), p2.push_back(std::numeric_limits<double>::quiet_NaN());
                }
            s2.push_back(s[i]), b2.push_back(breaks[i]), p2.push_back(pinned_[i]);
            if (i + 1 < n && pinned_[i] == 0.0)
                for (int h = kHalvings; h >= 1; --h) {
                    s2.push_back(s[i] + (s[i + 1] - s[i]) * std::ldexp(1.0, -h));
                    b2.push_back(false), p2.push_back(std::numeric_limits<double>::quiet_NaN());
                }
        }
        s.swap(s2), breaks.swap(b2), pinned_.swap(p2);
        n = s.size();
    }
    rest_.assign(n, false);
    for (size_t i = 0; i < n; ++i) rest_[i] = pinned_[i] == 0.0;

    // The path at the grid points (both sides of a breakpoint) and inside each interval.
    q.resize(n);
    right.resize(n);
    left_slot_.assign(n, -1);
    for (size_t i = 0; i < n; ++i) {
        const JointPathPoint p = path(s[i]);
        q[i] = p.q;
        right[i] = point_data(model, p);
        if (breaks[i]) {
            left_slot_[i] = static_cast<int>(left_.size());
            left_.push_back(point_data(model, path(s[i] - 1e-9 * std::max(1.0, std::abs(s[i])))));
        }
    }
    sample_begin_.assign(n, 0);
    const size_t rests = static_cast<size_t>(std::count(rest_.begin(), rest_.end(), true));
    sample_theta_.reserve(3 * (n - 1) + 8 * rests);
    sample_point_.reserve(3 * (n - 1) + 8 * rests);
    constexpr double kInner[] = {0.25, 0.5, 0.75};
    // Next to a rest point the speed grows like sqrt(s): sampled densely towards it.
    constexpr double kTowardsRest[] = {1.0 / 1024, 1.0 / 256, 1.0 / 64, 1.0 / 16};
    auto sample = [&](size_t i, double th) {
        sample_theta_.push_back(th);
        sample_point_.push_back(point_data(model, path(s[i] + th * (s[i + 1] - s[i]))));
    };
    for (size_t i = 0; i + 1 < n; ++i) {
        sample_begin_[i] = sample_theta_.size();
        if (rest_[i])
            for (double th : kTowardsRest) sample(i, th);
        for (double th : kInner) sample(i, th);
        if (rest_[i + 1])
            for (int h = 3; h >= 0; --h) sample(i, 1.0 - kTowardsRest[h]);
    }
    sample_begin_[n - 1] = sample_theta_.size();
    quick_.assign(n - 1, 3u);
    at_speed.assign(n, 0u);
}

void Solver::run(int most) {
    while (!settled_ && passes < std::min(most, kMaxPasses)) {
        ++passes;
        backward();
        forward();
        const bool relaxed = passes == 1 && lim.coulomb() && resolve_coulomb();
        const bool braking = lim.drives() && resolve_efficiency();
        const bool tightened = tighten();
        settled_ = !tightened && !relaxed && !braking;
    }
    smallest_factor = 1.0;
    for (const Factors& f : factors_) smallest_factor = std::min(smallest_factor, f.smallest());  // (none: 1)
}

void Solver::backward() {
    const size_t n = s.size();
    k.assign(n, Interval{0.0, 0.0});
    const double x_end = pinned_.back();
    k[n - 1] = {x_end, x_end};
    const double end_limit = std::min(dynamic_limit(lim, left(n - 1), at_speed[n - 1], x_end), [&] {
        double cap = kInf;
        if (lim.velocity)
            for (int j = 0; j < 2; ++j)
                if (left(n - 1).dq[j] != 0.0) cap = std::min(cap, sq(lim.vmax[j] / left(n - 1).dq[j]));
        return cap;
    }());
    if (x_end > end_limit * (1.0 + 1e-9))
        throw TimeOptimalFailure("time-optimal profile: the end speed " + speed(s.back(), x_end) +
                                     " violates the limits at the end of the path (at most " +
                                     speed(s.back(), end_limit) + " there)",
                                 s.back());
    IntervalRows ir;
    double guess = x_end;
    for (size_t i = n - 1; i-- > 0;) {
        rows_of(i, ir);
        // The top of K_i expected from the two after it.
        if (i + 2 < n && std::isnan(pinned_[i + 1]))
            guess = std::max(0.0, k[i + 1].hi + (k[i + 1].hi - k[i + 2].hi) * (s[i + 1] - s[i]) / (s[i + 2] - s[i + 1]));
        k[i] = controllable(ir, k[i + 1], std::max(guess, 1e-300));
        if (k[i].empty())
            throw TimeOptimalFailure("time-optimal profile: no motion satisfies the limits at " + where(s[i]) +
                                         (std::isnan(pinned_[i + 1]) || i + 2 == n
                                              ? std::string(" (are the torque limits too low to hold the arm?)")
                                              : " (the path speed " + speed(s[i + 1], pinned_[i + 1]) +
                                                    " asked at " + where(s[i + 1]) + " cannot be reached or left within the limits)"),
                                     s[i]);
        if (!std::isnan(pinned_[i]) && i > 0) {
            const double v = pinned_[i];
            if (v > k[i].hi * (1.0 + 1e-9) || v < k[i].lo * (1.0 - 1e-9))
                throw TimeOptimalFailure("time-optimal profile: the path speed " + speed(s[i], v) + " asked at " +
                                             where(s[i]) + " cannot be brought to the end within the limits (possible there: " +
                                             speed(s[i], std::max(k[i].lo, 0.0)) + " to " +
                                             speed(s[i], k[i].hi) + ")",
                                         s[i]);
            k[i] = {v, v};
        }
        guess = k[i].hi;  // (for the next when it has no two after it)
    }
    const double x_start = pinned_.front();
    if (x_start > k[0].hi * (1.0 + 1e-9) || x_start < k[0].lo * (1.0 - 1e-9))
        throw TimeOptimalFailure("time-optimal profile: a start at path speed " + speed(0.0, x_start) +
                                     " cannot be brought to the end within the limits (possible: " +
                                     speed(0.0, std::max(k[0].lo, 0.0)) + " to " +
                                     speed(0.0, k[0].hi) + ")",
                                 0.0);
}

void Solver::forward() {
    const size_t n = s.size();
    x.assign(n, 0.0);
    u.assign(n, 0.0);
    t.assign(n, 0.0);
    x[0] = std::clamp(pinned_.front(), k[0].lo, k[0].hi);
    IntervalRows ir;
    IntervalLp lp;
    for (size_t i = 0; i + 1 < n; ++i) {
        rows_of(i, ir);
        const double delta = s[i + 1] - s[i];
        double y = largest_y(ir, x[i], k[i + 1].lo, k[i + 1].hi);
        if (y < 0.0) {
            // x_i lies in K_i, so some u is admissible; on the boundary of K_i rounding can leave none
            // exactly: the largest u of the linearised limits is then within rounding of them.
            linearise(ir, x[i], k[i + 1].hi, k[i + 1], std::max(k[i + 1].hi, 1e-12), lp);
            const Interval us = feasible_u(lp, x[i]);
            const double ui = us.empty() ? 0.5 * (us.lo + us.hi) : us.hi;
            y = std::clamp(x[i] + 2.0 * delta * (std::isfinite(ui) ? ui : 0.0), k[i + 1].lo, k[i + 1].hi);
        }
        x[i + 1] = std::max(y, 0.0);
        if (!std::isnan(pinned_[i + 1])) x[i + 1] = pinned_[i + 1];
        u[i] = (x[i + 1] - x[i]) / (2.0 * delta);
        const double v_sum = std::sqrt(x[i]) + std::sqrt(x[i + 1]);
        // The path speed is 0 at both ends of an interval only where the limits allow no motion at all
        // (e.g. a velocity limit so small that its square underflows): the arm would never get there.
        if (!(v_sum > 0.0) || !std::isfinite(2.0 * delta / v_sum))
            throw TimeOptimalFailure("time-optimal profile: the limits allow no motion along the path at " + where(s[i]) +
                                         " (the largest path speed there is 0); check robot.max_velocity, "
                                         "max_acceleration and max_torque",
                                     s[i]);
        t[i + 1] = t[i] + 2.0 * delta / v_sum;
    }
    u[n - 1] = u[n - 2];
}

// Where the first solution shows a joint's Coulomb friction changing slowly across an interval (less
// than half the smoothing speed eps) or saturated at both ends, the check between grid points resolves
// it: the bound by the worse end is dropped there.
bool Solver::resolve_coulomb() {
    bool any = false;
    for (size_t i = 0; i + 1 < s.size(); ++i)
        for (int j = 0; j < 2; ++j) {
            if (!(quick_[i] & (1u << j)) || !lim.coulomb(j)) continue;
            const double qd0 = right[i].dq[j] * std::sqrt(x[i]), qd1 = left(i + 1).dq[j] * std::sqrt(x[i + 1]);
            const double eps = 1.0 / lim.inv_eps;
            const bool slow = std::abs(qd1 - qd0) <= 0.5 * eps && !rest_[i] && !rest_[i + 1];
            const bool saturated = qd0 * qd1 > 0.0 && std::min(std::abs(qd0), std::abs(qd1)) > 10.0 * eps;
            if (!slow && !saturated) continue;
            quick_[i] &= ~(1u << j);
            const double change = std::abs(std::tanh(qd1 * lim.inv_eps) - std::tanh(qd0 * lim.inv_eps));
            if (lim.torque && lim.fc[j] * change > 1e-9 * lim.tmax[j]) any = true;
            const DriveLimit& dl = lim.drive[j];
            if (dl.d && (dl.cm + dl.e_motoring * lim.fc[j]) * change > 1e-9 * dl.stall) any = true;
        }
    return any;
}

bool Solver::resolve_efficiency() {
    bool any = false;
    const double fast = 16.0 * lim.smoothing;
    for (size_t i = 0; i < s.size(); ++i)
        for (int j = 0; j < 2; ++j) {
            if ((at_speed[i] >> j) & 1u || !lim.drive[j].d || lim.drive[j].d->efficiency == 1.0) continue;
            const double w = std::sqrt(x[i]);
            if (std::abs(right[i].dq[j]) * w >= fast && std::abs(left(i).dq[j]) * w >= fast) {
                at_speed[i] |= 1u << j;
                any = true;
            }
        }
    return any;
}

// Checks each interval's limits between its grid points (x is linear in s there) and tightens, on that
// interval only, each limit that is exceeded.
bool Solver::tighten() {
    const size_t n = s.size();
    bool any = false;
    constexpr int kLimits = Factors::kCount;
    constexpr int kMaxSamples = 16;
    double theta[kMaxSamples];
    double value[kLimits][kMaxSamples];
    const std::vector<Factors> current = factors_;  // the factors this solution was made with (empty: none)
    for (size_t i = 0; i + 1 < n; ++i) {
        const size_t b = sample_begin_[i], e = sample_begin_[i + 1];
        const int m = static_cast<int>(e - b) + 2;
        const double xi = x[i], xe = x[i + 1], ui = u[i];
        // The Coulomb friction at both ends: the torque between them is bounded with the worse of the two
        // where the rows do so.
        double coulomb0[2], coulomb1[2];
        bool cross[2][2];
        for (int j = 0; j < 2; ++j) {
            coulomb0[j] = lim.fc[j] * std::tanh(right[i].dq[j] * std::sqrt(xi) * lim.inv_eps);
            coulomb1[j] = lim.fc[j] * std::tanh(left(i + 1).dq[j] * std::sqrt(xe) * lim.inv_eps);
            for (int side = 0; side < 2; ++side)
                cross[j][side] = needs_cross(lim.torque && lim.fc[j] != 0.0, side == 0 ? 1.0 : -1.0, right[i].dq[j],
                                             left(i + 1).dq[j], rest_[i], rest_[i + 1], quick_[i] & (1u << j));
        }
        for (int h = 0; h < m; ++h) {
            const double th = h == 0 ? 0.0 : h == m - 1 ? 1.0 : sample_theta_[b + static_cast<size_t>(h) - 1];
            const PointData& p = h == 0 ? right[i] : h == m - 1 ? left(i + 1) : sample_point_[b + static_cast<size_t>(h) - 1];
            theta[h] = th;
            const double xs = h == 0 ? xi : h == m - 1 ? xe : xi + th * (xe - xi), w = std::sqrt(std::max(xs, 0.0));
            for (int j = 0; j < 2; ++j) {
                const double qd = p.dq[j] * w;
                const double coulomb = lim.fc[j] != 0.0 ? lim.fc[j] * std::tanh(qd * lim.inv_eps) : 0.0;
                const double rest = p.a[j] * ui + p.b[j] * xs + p.c[j] + lim.fv[j] * qd;  // all but Coulomb
                const double upper = cross[j][0] ? std::max(coulomb0[j], coulomb1[j]) : coulomb;
                const double lower = cross[j][1] ? std::min(coulomb0[j], coulomb1[j]) : coulomb;
                value[Factors::torque(j, 0)][h] = rest + upper;
                value[Factors::torque(j, 1)][h] = -(rest + lower);
                const double qdd = p.dq[j] * ui + p.ddq[j] * xs;
                value[Factors::accel(j, 0)][h] = qdd;
                value[Factors::accel(j, 1)][h] = -qdd;
                value[Factors::velocity(j)][h] = std::abs(qd);
                if (const DriveLimit& dl = lim.drive[j]; dl.d) {  // the true motor torque over the curve there
                    const double tau_m = motor_torque(*dl.d, rest + coulomb, qd, qdd, lim.smoothing);
                    const double curve = std::max(peak_torque(*dl.d, dl.d->gear_ratio * qd), 1e-12 * dl.stall);
                    value[Factors::motor(j, 0)][h] = tau_m / curve;
                    value[Factors::motor(j, 1)][h] = -tau_m / curve;
                }
            }
        }
        // Where a motor speed passes a corner of its curve between two samples, the ratio there.
        double corner[kLimits];
        std::fill(corner, corner + kLimits, -kInf);
        for (int j = 0; j < 2; ++j) {
            const DriveLimit& dl = lim.drive[j];
            if (!dl.d) continue;
            for (int h = 0; h + 1 < m; ++h) {
                const PointData& p0 = h == 0 ? right[i] : sample_point_[b + static_cast<size_t>(h) - 1];
                const PointData& p1 = h + 1 == m - 1 ? left(i + 1) : sample_point_[b + static_cast<size_t>(h)];
                auto speed = [&](const PointData& p, double th) {
                    return dl.d->gear_ratio * std::abs(p.dq[j]) * std::sqrt(std::max(xi + th * (xe - xi), 0.0));
                };
                const double w0 = speed(p0, theta[h]), w1 = speed(p1, theta[h + 1]);
                for (const TorqueSpeedPoint& c : dl.d->torque_speed) {
                    if (!(c.speed > 0.0) || (w0 > c.speed) == (w1 > c.speed)) continue;
                    const double r = w0 < c.speed ? curve_corner_ratio(i, j, c.speed, theta[h], theta[h + 1])
                                                  : curve_corner_ratio(i, j, c.speed, theta[h + 1], theta[h]);
                    corner[Factors::motor(j, 0)] = std::max(corner[Factors::motor(j, 0)], r);
                    corner[Factors::motor(j, 1)] = std::max(corner[Factors::motor(j, 1)], -r);
                }
            }
        }
        // A limit exceeded here is lowered here by 1.5 times the excess, and on the neighbouring intervals
        // by the excess (they are next to bind, and the profile would zig-zag between them).
        auto check = [&](int l, double limit) {
            const double ratio = std::max(estimated_maximum(theta, value[l], m), corner[l]) / limit;
            if (!(ratio > 1.0 + kBetweenTolerance)) return;
            if (factors_.empty()) factors_.assign(n - 1, Factors{});
            auto lower = [&](size_t at, double by) {
                const double was = current.empty() ? 1.0 : current[at].f[l];
                factors_[at].f[l] = std::min(factors_[at].f[l], was * std::max(0.5, 1.0 - by * (ratio - 1.0) - 1e-9));
            };
            lower(i, 1.5);
            if (i > 0) lower(i - 1, 1.0);
            if (i + 2 < n) lower(i + 1, 1.0);
            any = true;
        };
        for (int j = 0; j < 2; ++j)
            for (int side = 0; side < 2; ++side) {
                if (lim.torque) check(Factors::torque(j, side), lim.tmax[j]);
                if (lim.acceleration) check(Factors::accel(j, side), lim.amax[j]);
                if (lim.velocity && side == 0) check(Factors::velocity(j), lim.vmax[j]);
                if (lim.drive[j].d) check(Factors::motor(j, side), 1.0);
            }
    }
    return any;
}

std::vector<double> Solver::refined_grid() const {
    constexpr double kCurveStep = 2.5e-4;
    constexpr int kMostSplits = 16;
    std::vector<double> out;
    out.reserve(base_.size());
    size_t at = 0;  // base_[k] = s[at]
    auto curve_at = [&](size_t i, int j) {
        const DriveParameters& d = *lim.drive[j].d;
        return peak_torque(d, d.gear_ratio * right[i].dq[j] * std::sqrt(std::max(x[i], 0.0)));
    };
    for (size_t k = 0; k + 1 < base_.size(); ++k) {
        size_t next = at;
        while (s[next] < base_[k + 1]) ++next;
        double change = 0.0;
        for (int j = 0; j < 2; ++j) {
            if (!lim.drive[j].d) continue;
            const double t0 = curve_at(at, j), t1 = curve_at(next, j), top = std::max(t0, t1);
            if (top > 0.0) change = std::max(change, std::abs(t1 - t0) / top);
        }
        const int pieces = std::clamp(static_cast<int>(std::ceil(change / kCurveStep)), 1, kMostSplits);
        for (int p = 0; p < pieces; ++p) out.push_back(base_[k] + (base_[k + 1] - base_[k]) * p / pieces);
        at = next;
    }
    out.push_back(base_.back());
    return out;
}

double Solver::curve_corner_ratio(size_t i, int j, double w, double below, double above) const {
    const DriveParameters& d = *lim.drive[j].d;
    const double xi = x[i], xe = x[i + 1], ui = u[i], delta = s[i + 1] - s[i];
    auto at = [&](double th, double& ratio) {  // the motor speed there; its torque over the curve in `ratio`
        const PointData p = point_data(model_, path_(s[i] + th * delta));
        const double xs = std::max(xi + th * (xe - xi), 0.0), qd = p.dq[j] * std::sqrt(xs);
        const double qdd = p.dq[j] * ui + p.ddq[j] * xs;
        const double tau = p.a[j] * ui + p.b[j] * xs + p.c[j] + lim.fv[j] * qd + lim.fc[j] * std::tanh(qd * lim.inv_eps);
        const double curve = std::max(peak_torque(d, d.gear_ratio * qd), 1e-12 * lim.drive[j].stall);
        ratio = motor_torque(d, tau, qd, qdd, lim.smoothing) / curve;
        return d.gear_ratio * std::abs(qd);
    };
    double ratio = 0.0;
    for (int it = 0; it < 50 && std::abs(above - below) > 1e-15; ++it) {
        const double mid = 0.5 * (below + above);
        (at(mid, ratio) > w ? above : below) = mid;
    }
    at(below, ratio);
    double r = ratio;
    at(above, ratio);
    // The corner itself (the largest |ratio| of its two sides; sign kept for the side it belongs to).
    if (std::abs(ratio) > std::abs(r)) r = ratio;
    return r;
}

}  // namespace

TimeOptimalProfile::TimeOptimalProfile(const RobotModel& model, const JointPath& path, double length,
                                       const TimeOptimalOptions& options) {
    const RobotParameters& p = model.parameters();
    if (!p.max_torque && !p.max_velocity && !p.max_acceleration && !p.drives)
        throw std::invalid_argument("a time-optimal profile needs robot.max_torque, max_velocity, max_acceleration or drives");
    if (!(length > 0.0) || (options.grid_points.empty() && options.grid < 2))
        throw std::invalid_argument("a time-optimal profile needs a path and a grid");
    if (!(options.v0 >= 0.0) || !(options.v1 >= 0.0) || !std::isfinite(options.v0) || !std::isfinite(options.v1))
        throw std::invalid_argument("a time-optimal profile needs finite end speeds >= 0");
    std::unique_ptr<Solver> solved = std::make_unique<Solver>(model, path, length, options);
    if (solved->lim.drives()) {
        // Where a torque-speed curve changes quickly along the first pass's solution, solved on a grid
        // that is finer there.
        solved->run(1);
        TimeOptimalOptions finer = options;
        finer.grid_points = solved->refined_grid();
        if (finer.grid_points.size() > solved->base_size()) solved = std::make_unique<Solver>(model, path, length, finer);
    }
    solved->run();
    Solver& solver = *solved;
    s_ = std::move(solver.s);
    x_ = std::move(solver.x);
    u_ = std::move(solver.u);
    t_ = std::move(solver.t);
    scale_ = solver.smallest_factor;
    passes_ = solver.passes;

    // The phase plane and the limit closest to binding at each point.
    const size_t n = s_.size();
    phase_.assign(n, PhasePoint{});
    double mvc = 1.0;
    for (size_t i = 0; i < n; ++i) {
        const PointData& pd = solver.right[i];
        const Vec2& q = solver.q[i];
        PhasePoint& ph = phase_[i];
        ph.s = s_[i];
        ph.sd = std::sqrt(x_[i]);
        ph.sd_velocity = kInf;
        if (solver.lim.velocity)  // the joints' and the motors' speed limits
            for (int j = 0; j < 2; ++j)
                if (pd.dq[j] != 0.0) ph.sd_velocity = std::min(ph.sd_velocity, solver.lim.vmax[j] / std::abs(pd.dq[j]));
        mvc = dynamic_limit(solver.lim, pd, solver.at_speed[i], std::isfinite(mvc) && mvc > 0.0 ? mvc : std::max(solver.k[i].hi, 1.0));
        ph.sd_dynamic = std::sqrt(std::max(mvc, 0.0));
        ph.sd_controllable = std::sqrt(std::max(solver.k[i].hi, 0.0));
        ph.binding = most_used_limit(model, q, pd.dq * ph.sd, pd.dq * u_[i] + pd.ddq * x_[i]);
    }
}

TimeOptimalProfile TimeOptimalProfile::part(double s_begin, double s_end, double scale) const {
    auto index_of = [&](double v) {
        const auto it = std::lower_bound(s_.begin(), s_.end(), v);
        size_t i = static_cast<size_t>(it - s_.begin());
        if (i > 0 && (i == s_.size() || v - s_[i - 1] < s_[i] - v)) --i;
        return i;
    };
    const size_t a = index_of(s_begin), b = index_of(s_end);
    if (!(b > a) || !(scale > 0.0)) throw std::invalid_argument("TimeOptimalProfile::part: an empty part");
    TimeOptimalProfile p;
    const double s0 = s_[a], t0 = t_[a];
    for (size_t i = a; i <= b; ++i) {
        p.s_.push_back((s_[i] - s0) * scale);
        p.x_.push_back(x_[i] * scale * scale);
        p.u_.push_back(u_[i] * scale);
        p.t_.push_back(t_[i] - t0);
        PhasePoint ph = phase_[i];
        ph.s = (ph.s - s0) * scale;
        ph.sd *= scale;
        ph.sd_velocity *= scale;
        ph.sd_dynamic *= scale;
        ph.sd_controllable *= scale;
        p.phase_.push_back(ph);
    }
    p.s_.back() = (s_[b] - s0) * scale;
    p.u_.back() = p.u_[p.u_.size() - 2];
    p.scale_ = scale_;
    p.passes_ = passes_;
    return p;
}

ScalarState TimeOptimalProfile::at(double t) const {
    if (t <= 0.0) return {0.0, std::sqrt(x_.front()), u_.front()};
    if (t >= t_.back()) return {s_.back(), std::sqrt(x_.back()), u_[u_.size() - 2]};
    const size_t i = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    const double tau = t - t_[i], v = std::sqrt(x_[i]), a = u_[i];
    // Strictly before the next grid point: where it is a breakpoint of the path, the path is then
    // evaluated on this interval's side of it.
    return {std::min(s_[i] + v * tau + 0.5 * a * tau * tau, std::nextafter(s_[i + 1], s_[i])), v + a * tau, a};
}

}  // namespace scarasim
