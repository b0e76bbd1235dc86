// RAII wrapper of SUNDIALS CVODE for small dense ODE systems y' = f(t, y) with root functions.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "scarasim/core/enum_names.hpp"

namespace scarasim {

/// The ODE a CvodeIntegrator integrates. Implementations must not allocate in rhs() or roots().
class OdeSystem {
public:
    virtual ~OdeSystem() = default;
    virtual int size() const = 0;
    /// ydot = f(t, y).
    virtual void rhs(double t, const double* y, double* ydot) = 0;
    virtual int root_count() const { return 0; }
    /// g_i(t, y); CVODE stops where one changes sign.
    virtual void roots(double /*t*/, const double* /*y*/, double* /*g*/) {}
};

struct IntegratorStats {
    long steps = 0;               ///< internal steps
    long rhs_evaluations = 0;     ///< calls of f, including those for the finite-difference Jacobian
    long jacobian_evaluations = 0;
    long error_test_failures = 0;
    long nonlinear_failures = 0;
};

/// The integration could not go on (a CVODE call failed, too many steps): the run ends with what it has.
class IntegratorFailure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// BDF (stiff) or Adams–Moulton (non-stiff, e.g. free motion).
enum class IntegrationMethod { bdf, adams };
inline constexpr NameTable<IntegrationMethod, 2> kIntegrationMethodNames{
    {{IntegrationMethod::bdf, "bdf"}, {IntegrationMethod::adams, "adams"}}};
inline const char* to_string(IntegrationMethod method) { return name_in(kIntegrationMethodNames, method); }

class CvodeIntegrator {
public:
    using Method = IntegrationMethod;

    /// BDF (stiff) or Adams–Moulton, Newton iteration with a dense linear solver and CVODE's
    /// difference-quotient Jacobian; scalar tolerances.
    CvodeIntegrator(OdeSystem& system, Method method, double rtol, double atol);
    ~CvodeIntegrator();
    CvodeIntegrator(const CvodeIntegrator&) = delete;
    CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

    /// Sets the state y(t0). Call before the first advance.
    void reset(double t0, const double* y0);
    /// Starts the method afresh from y(t0) (CVodeReInit: order 1, no history), keeping the settings and
    /// the statistics so far: where the right-hand side is not smooth, no step may straddle the kink.
    void restart(double t0, const double* y0);

    /// The solver takes no step past t_stop (CVODE's stop time); advancing to it lands on it exactly. It
    /// holds until reached (or the next restart).
    void set_stop_time(double t_stop);

    /// How far the solver's own steps have gone [s] (at or past the last output time).
    double current_time() const;
    /// The state at t within the solver's last step, by its interpolating polynomial (CVodeGetDky).
    void state_at(double t, double* y) const;

    enum class Outcome { reached, root };
    /// Integrates to `t_out` (CV_NORMAL: the solver steps past it, up to a stop time, and interpolates).
    /// Returns root with `t` set to the root time and `root_signs` (one per root function: +1/-1
    /// rising/falling, 0 none) when a root function crossed zero first. y holds the state at `t`. Throws
    /// IntegratorFailure naming the CVODE call on failure.
    Outcome advance(double t_out, double& t, double* y, int* root_signs = nullptr);

    IntegratorStats stats() const;
    /// Internal steps so far (stats().steps, cheaper).
    long steps() const;
    void set_max_steps(long steps);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace scarasim
