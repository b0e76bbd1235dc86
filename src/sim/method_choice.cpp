#include "scarasim/sim/method_choice.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "scarasim/core/error.hpp"

namespace scarasim {

double fastest_mode(OdeSystem& ode, double t, const double* y) {
    constexpr int n = 4;
    if (ode.size() != n) throw std::invalid_argument("fastest_mode: a 4-state ODE");
    Eigen::Matrix4d jacobian;
    double plus[n], minus[n], f_plus[n], f_minus[n];
    for (int j = 0; j < n; ++j) {
        std::copy(y, y + n, plus);
        std::copy(y, y + n, minus);
        const double h = 1e-9 * (1.0 + std::abs(y[j]));
        plus[j] += h;
        minus[j] -= h;
        ode.rhs(t, plus, f_plus);
        ode.rhs(t, minus, f_minus);
        for (int i = 0; i < n; ++i) jacobian(i, j) = (f_plus[i] - f_minus[i]) / (2.0 * h);
    }
    if (!jacobian.allFinite()) return 0.0;
    const Eigen::EigenSolver<Eigen::Matrix4d> eigen(jacobian, false);
    if (eigen.info() != Eigen::Success) return jacobian.cwiseAbs().rowwise().sum().maxCoeff();  // a bound
    return eigen.eigenvalues().cwiseAbs().maxCoeff();
}

FastestMode fastest_mode(OdeSystem& ode, const std::vector<ProbeState>& probes) {
    FastestMode worst;
    for (const ProbeState& p : probes) {
        const double mode = fastest_mode(ode, p.t, p.y);
        if (mode > worst.rate) worst = {mode, p.t};
    }
    return worst;
}

MethodChoice choose_method(MethodSetting setting, const FastestMode& fastest,
                           const std::function<std::string()>& cause) {
    MethodChoice choice;
    choice.setting = setting;
    choice.fastest_mode = fastest.rate;
    choice.fastest_at = fastest.at;
    const std::string mode = "fastest mode of the closed loop " + format_significant(choice.fastest_mode, 3) +
                             " 1/s (at t = " + format_significant(choice.fastest_at, 4) + " s)";
    switch (setting) {
        case MethodSetting::bdf:
            choice.method = IntegrationMethod::bdf;
            choice.reason = "simulate.method: bdf; " + mode;
            break;
        case MethodSetting::adams:
            choice.method = IntegrationMethod::adams;
            choice.reason = "simulate.method: adams; " + mode;
            break;
        case MethodSetting::automatic:
            if (choice.fastest_mode >= kStiffMode) {
                choice.method = IntegrationMethod::bdf;
                const std::string why = cause ? cause() : "";
                choice.reason = "auto: " + mode + " >= " + format_significant(kStiffMode) + " 1/s: stiff" +
                                (why.empty() ? "" : " (" + why + ")") + ", BDF";
            } else {
                choice.method = IntegrationMethod::adams;
                choice.reason = "auto: " + mode + " < " + format_significant(kStiffMode) + " 1/s: not stiff, Adams";
            }
            break;
    }
    return choice;
}

}  // namespace scarasim
