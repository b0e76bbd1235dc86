// Which CVODE method integrates a closed loop: what the task asks (`simulate.method`), and for `auto`
// (the default) a choice from the stiffness of the closed loop, with the reason in words.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "scarasim/core/enum_names.hpp"
#include "scarasim/sim/cvode_integrator.hpp"

namespace scarasim {

/// simulate.method: `auto` chooses per run (choose_method), `bdf` and `adams` are used as given.
enum class MethodSetting { automatic, bdf, adams };
inline constexpr NameTable<MethodSetting, 3> kMethodSettingNames{
    {{MethodSetting::automatic, "auto"}, {MethodSetting::bdf, "bdf"}, {MethodSetting::adams, "adams"}}};
inline const char* to_string(MethodSetting setting) { return name_in(kMethodSettingNames, setting); }

/// A closed loop whose fastest mode is at least this is stiff [1/s]: Adams–Moulton's step would be held
/// by its stability (h |lambda| of order 1) below what accuracy needs, BDF's is not. Measured
/// (bench/methods.py, README "Integration method"): BDF takes fewer steps than Adams from PD gains of
/// kp 1e4 (2 640 1/s) up, Adams from kp 1e3 (835 1/s) and Coulomb smoothing over 1 deg/s (854 1/s) down.
inline constexpr double kStiffMode = 1500.0;

/// A state of the closed loop at which to measure its stiffness: time [s] and y = [q, qd] [rad, rad/s].
struct ProbeState {
    double t;
    double y[4];
};

/// What ran and why.
struct MethodChoice {
    MethodSetting setting = MethodSetting::automatic;
    IntegrationMethod method = IntegrationMethod::bdf;
    double fastest_mode = 0.0;  ///< max |eigenvalue| of df/dy over the probes [1/s]
    double fastest_at = 0.0;    ///< the probe's time where it is largest [s]
    std::string reason;         ///< e.g. "auto: fastest mode of the closed loop 38.2 1/s < 200 1/s: not stiff"
};

/// The spectral radius of the ODE's Jacobian at (t, y) [1/s], by central differences of rhs
/// (steps 1e-9 (1 + |y_i|): small against any Coulomb smoothing the reader accepts).
double fastest_mode(OdeSystem& ode, double t, const double* y);

/// The largest fastest_mode over states of the loop, and where.
struct FastestMode {
    double rate = 0.0;  ///< [1/s]
    double at = 0.0;    ///< the probe's time [s]
};
FastestMode fastest_mode(OdeSystem& ode, const std::vector<ProbeState>& probes);

/// `setting` as given, or for `automatic` BDF where the closed loop's fastest mode is at least
/// kStiffMode and Adams elsewhere. `cause`, asked only for a stiff loop under `automatic`, names what
/// makes it stiff (e.g. "Coulomb friction smoothed over 0.001 rad/s"), for the reason.
MethodChoice choose_method(MethodSetting setting, const FastestMode& fastest,
                           const std::function<std::string()>& cause = {});

}  // namespace scarasim
