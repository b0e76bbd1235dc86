#include "scarasim/sim/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <stdexcept>

#include "small_dense_solver.hpp"
#include "small_vector_operations.hpp"
#include "sundials_compat.hpp"

namespace scarasim {

namespace {

using sundials_compat::check_flag;
using sundials_compat::check_pointer;
using sundials_compat::ContextObject;
using sundials_compat::LinearSolverObject;
using sundials_compat::MatrixObject;
using sundials_compat::VectorObject;
using sundials_compat::real;

// Owners of each SUNDIALS object, released in reverse order of creation.
struct ContextDeleter { void operator()(SUNContext c) const { SUNContext_Free(&c); } };
struct VectorDeleter { void operator()(N_Vector v) const { N_VDestroy(v); } };
struct MatrixDeleter { void operator()(SUNMatrix m) const { SUNMatDestroy(m); } };
struct SolverDeleter { void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); } };
struct CvodeDeleter { void operator()(void* mem) const { CVodeFree(&mem); } };

}  // namespace

struct CvodeIntegrator::Impl {
    OdeSystem& system;
    sundials_compat::MessageRecorder messages;  // SUNDIALS' last message; outlives the context
    std::unique_ptr<ContextObject, ContextDeleter> context;
    std::unique_ptr<VectorObject, VectorDeleter> y;
    std::unique_ptr<MatrixObject, MatrixDeleter> matrix;
    std::unique_ptr<LinearSolverObject, SolverDeleter> solver;
    std::unique_ptr<void, CvodeDeleter> cvode;
    bool initialised = false;
    double rtol, atol;
    int method;
    long max_steps = 100000;
    IntegratorStats before_restarts;  ///< what CVODE counted before its last restart

    explicit Impl(OdeSystem& s) : system(s) {}

    static int rhs(real t, N_Vector y, N_Vector ydot, void* user) {
        static_cast<Impl*>(user)->system.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
        return 0;
    }
    static int roots(real t, N_Vector y, real* g, void* user) {
        static_cast<Impl*>(user)->system.roots(t, N_VGetArrayPointer(y), g);
        return 0;
    }
};

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, Method method, double rtol, double atol)
    : impl_(std::make_unique<Impl>(system)) {
    SUNContext context = nullptr;
    check_flag(sundials_compat::create_context(&context), "SUNContext_Create");
    impl_->context.reset(context);
    impl_->messages.listen_to(context);
    impl_->rtol = rtol;
    impl_->atol = atol;
    impl_->method = method == Method::bdf ? CV_BDF : CV_ADAMS;
    const int n = system.size();
    impl_->y.reset(check_pointer(N_VNew_Serial(n, context), "N_VNew_Serial"));
    use_small_vector_operations(impl_->y.get());
    impl_->matrix.reset(check_pointer(SUNDenseMatrix(n, n, context), "SUNDenseMatrix"));
    SUNLinearSolver solver = small_dense_solver(n, context);
    if (!solver) solver = check_pointer(SUNLinSol_Dense(impl_->y.get(), impl_->matrix.get(), context), "SUNLinSol_Dense");
    impl_->solver.reset(solver);
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::set_max_steps(long steps) { impl_->max_steps = steps; }

void CvodeIntegrator::reset(double t0, const double* y0) {
    Impl& d = *impl_;
    std::copy(y0, y0 + d.system.size(), N_VGetArrayPointer(d.y.get()));
    d.cvode.reset(check_pointer(CVodeCreate(d.method, d.context.get()), "CVodeCreate"));
    void* mem = d.cvode.get();
    d.messages.listen_to_cvode(mem);
    d.before_restarts = {};
    check_flag(CVodeInit(mem, &Impl::rhs, t0, d.y.get()), "CVodeInit");
    check_flag(CVodeSetUserData(mem, &d), "CVodeSetUserData");
    check_flag(CVodeSStolerances(mem, d.rtol, d.atol), "CVodeSStolerances");
    check_flag(CVodeSetLinearSolver(mem, d.solver.get(), d.matrix.get()), "CVodeSetLinearSolver");
    check_flag(CVodeSetMaxNumSteps(mem, d.max_steps), "CVodeSetMaxNumSteps");
    if (d.system.root_count() > 0) check_flag(CVodeRootInit(mem, d.system.root_count(), &Impl::roots), "CVodeRootInit");
    d.initialised = true;
}

void CvodeIntegrator::restart(double t0, const double* y0) {
    Impl& d = *impl_;
    if (!d.initialised) throw std::logic_error("CvodeIntegrator::restart before reset");
    d.before_restarts = stats();  // CVodeReInit sets CVODE's counters to 0
    std::copy(y0, y0 + d.system.size(), N_VGetArrayPointer(d.y.get()));
    check_flag(CVodeReInit(d.cvode.get(), t0, d.y.get()), "CVodeReInit");
}

void CvodeIntegrator::set_stop_time(double t_stop) {
    if (!impl_->initialised) throw std::logic_error("CvodeIntegrator::set_stop_time before reset");
    check_flag(CVodeSetStopTime(impl_->cvode.get(), t_stop), "CVodeSetStopTime");
}

double CvodeIntegrator::current_time() const {
    real t = 0.0;
    check_flag(CVodeGetCurrentTime(impl_->cvode.get(), &t), "CVodeGetCurrentTime");
    return t;
}

void CvodeIntegrator::state_at(double t, double* y) const {
    Impl& d = *impl_;
    check_flag(CVodeGetDky(d.cvode.get(), t, 0, d.y.get()), "CVodeGetDky");
    std::copy(N_VGetArrayPointer(d.y.get()), N_VGetArrayPointer(d.y.get()) + d.system.size(), y);
}

CvodeIntegrator::Outcome CvodeIntegrator::advance(double t_out, double& t, double* y, int* root_signs) {
    Impl& d = *impl_;
    if (!d.initialised) throw std::logic_error("CvodeIntegrator::advance before reset");
    real reached = 0.0;
    const int flag = CVode(d.cvode.get(), t_out, d.y.get(), &reached, CV_NORMAL);
    check_flag(flag, "CVode", d.messages.last());
    t = reached;
    std::copy(N_VGetArrayPointer(d.y.get()), N_VGetArrayPointer(d.y.get()) + d.system.size(), y);
    if (flag == CV_ROOT_RETURN) {
        if (root_signs) check_flag(CVodeGetRootInfo(d.cvode.get(), root_signs), "CVodeGetRootInfo");
        return Outcome::root;
    }
    return Outcome::reached;
}

long CvodeIntegrator::steps() const {
    long n = 0;
    if (impl_->cvode) check_flag(CVodeGetNumSteps(impl_->cvode.get(), &n), "CVodeGetNumSteps");
    return n + impl_->before_restarts.steps;
}

IntegratorStats CvodeIntegrator::stats() const {
    IntegratorStats s;
    void* mem = impl_->cvode.get();
    if (!mem) return s;
    long lin_rhs = 0;
    check_flag(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps");
    check_flag(CVodeGetNumRhsEvals(mem, &s.rhs_evaluations), "CVodeGetNumRhsEvals");
    check_flag(CVodeGetNumLinRhsEvals(mem, &lin_rhs), "CVodeGetNumLinRhsEvals");
    check_flag(CVodeGetNumJacEvals(mem, &s.jacobian_evaluations), "CVodeGetNumJacEvals");
    check_flag(CVodeGetNumErrTestFails(mem, &s.error_test_failures), "CVodeGetNumErrTestFails");
    check_flag(CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_failures), "CVodeGetNumNonlinSolvConvFails");
    s.rhs_evaluations += lin_rhs;
    const IntegratorStats& b = impl_->before_restarts;
    s.steps += b.steps;
    s.rhs_evaluations += b.rhs_evaluations;
    s.jacobian_evaluations += b.jacobian_evaluations;
    s.error_test_failures += b.error_test_failures;
    s.nonlinear_failures += b.nonlinear_failures;
    return s;
}

}  // namespace scarasim
