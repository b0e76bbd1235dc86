#include "scarasim/model/jacobian_analysis.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace scarasim {

JacobianAnalysis analyse_jacobian(const RobotModel& model, const Vec2& q, double damping) {
    JacobianAnalysis a;
    a.j = jacobian(model, q);
    a.det = jacobian_determinant(model, q);
    a.manipulability = std::abs(a.det);
    // SVD of a 2x2 matrix in closed form: V rotates by theta = atan2(2 b, a - c) / 2, the angle that
    // diagonalises J^T J = [a b; b c]; sigma_1 = |J v_1| (the larger), sigma_2 = |det J| / sigma_1;
    // u_1 = J v_1 / sigma_1, u_2 the unit vector with J v_2 = sigma_2 u_2 (u_1 turned by +90 deg times
    // the sign of det J, which also holds when sigma_2 = 0).
    const Mat2 jtj = a.j.transpose() * a.j;
    const double theta = 0.5 * std::atan2(2.0 * jtj(0, 1), jtj(0, 0) - jtj(1, 1));
    Vec2 v1(std::cos(theta), std::sin(theta));
    Vec2 v2(-v1[1], v1[0]);
    if ((a.j * v2).squaredNorm() > (a.j * v1).squaredNorm()) std::swap(v1, v2);
    const double s1 = (a.j * v1).norm();
    const double s2 = s1 > 0.0 ? std::abs(a.det) / s1 : 0.0;
    Vec2 u1 = s1 > 0.0 ? Vec2(a.j * v1 / s1) : Vec2(1.0, 0.0);
    // Each direction is defined up to its sign: u_1 with a non-negative first component (the second
    // when the first is 0), v_1 with it so that J v_1 = sigma_1 u_1 still holds.
    if (u1[0] < 0.0 || (u1[0] == 0.0 && u1[1] < 0.0)) {
        u1 = -u1;
        v1 = -v1;
    }
    // u_2 is u_1 turned by +90 deg; v_2 takes the sign that makes J v_2 = sigma_2 u_2 (J v_2 is parallel to u_2).
    const Vec2 left(-u1[1], u1[0]);
    if (left.dot(a.j * v2) < 0.0) v2 = -v2;
    a.singular_values = Vec2(s1, s2);
    a.task_directions.col(0) = u1;
    a.task_directions.col(1) = left;
    a.joint_directions.col(0) = v1;
    a.joint_directions.col(1) = v2;
    const double smax = a.singular_values[0], smin = a.singular_values[1];
    a.condition = smin > 0.0 ? smax / smin : std::numeric_limits<double>::infinity();
    a.singular = smin < kSingularThreshold;
    if (!a.singular) a.inverse = a.j.inverse();
    a.damping = damping;
    a.damped_inverse = a.j.transpose() * (a.j * a.j.transpose() + damping * damping * Mat2::Identity()).inverse();
    return a;
}

}  // namespace scarasim
