// The two replacements inside CvodeIntegrator, each against SUNDIALS' own serial implementation.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include "scarasim/sim/cvode_integrator.hpp"
#include "../src/sim/small_dense_solver.hpp"
#include "../src/sim/small_vector_operations.hpp"
#include "../src/sim/sundials_compat.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

class SundialsParts : public ::testing::Test {
protected:
    void SetUp() override { ASSERT_EQ(sundials_compat::create_context(&context), sundials_compat::success); }
    void TearDown() override {
        for (N_Vector v : vectors) N_VDestroy(v);
        SUNContext_Free(&context);
    }
    N_Vector vector(bool small_ops, test::Sampler& sampler, double lo = -3.0, double hi = 3.0) {
        N_Vector v = N_VNew_Serial(4, context);
        if (small_ops) use_small_vector_operations(v);
        for (int i = 0; i < 4; ++i) NV_Ith_S(v, i) = sampler.uniform(lo, hi);
        vectors.push_back(v);
        return v;
    }
    N_Vector copy(bool small_ops, N_Vector from) {
        N_Vector v = N_VNew_Serial(4, context);
        if (small_ops) use_small_vector_operations(v);
        for (int i = 0; i < 4; ++i) NV_Ith_S(v, i) = NV_Ith_S(from, i);
        vectors.push_back(v);
        return v;
    }
    SUNContext context = nullptr;
    std::vector<N_Vector> vectors;
};

void expect_close(N_Vector a, N_Vector b, const char* what) {
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(NV_Ith_S(a, i), NV_Ith_S(b, i), 4e-16 * std::max(1.0, std::abs(NV_Ith_S(b, i)))) << what << " [" << i << "]";
}

TEST_F(SundialsParts, SmallVectorOperationsAgreeWithTheSerialOnes) {
    test::Sampler sampler(3);
    for (int trial = 0; trial < 50; ++trial) {
        // x, y and a weight w, each once with the replaced table and once with the serial one.
        N_Vector xs = vector(true, sampler), ys = vector(true, sampler), ws = vector(true, sampler, 0.1, 2.0);
        N_Vector xr = copy(false, xs), yr = copy(false, ys), wr = copy(false, ws);
        N_Vector zs = N_VClone(xs), zr = N_VClone(xr);  // clones inherit each table
        vectors.push_back(zs);
        vectors.push_back(zr);
        ASSERT_EQ(zs->ops->nvlinearsum, xs->ops->nvlinearsum);
        ASSERT_NE(zs->ops->nvlinearsum, zr->ops->nvlinearsum);

        const std::pair<double, double> coefficients[] = {{1, 1}, {1, -1}, {-1, 1}, {2.5, 1}, {1, 0.3}, {0.7, 0.7}, {0.7, -0.7}, {-1.5, 2}};
        for (const auto& [a, b] : coefficients) {
            N_VLinearSum(a, xs, b, ys, zs);
            N_VLinearSum(a, xr, b, yr, zr);
            expect_close(zs, zr, "linear sum");
            N_Vector into_s = copy(true, xs), into_r = copy(false, xr);  // z the same vector as x
            N_VLinearSum(a, into_s, b, ys, into_s);
            N_VLinearSum(a, into_r, b, yr, into_r);
            expect_close(into_s, into_r, "linear sum into x");
        }
        const std::function<void(N_Vector, N_Vector, N_Vector, N_Vector)> unary[] = {
            [](N_Vector, N_Vector, N_Vector, N_Vector z) { N_VConst(1.25, z); },
            [](N_Vector x, N_Vector y, N_Vector, N_Vector z) { N_VProd(x, y, z); },
            [](N_Vector x, N_Vector, N_Vector, N_Vector z) { N_VScale(-0.3, x, z); },
            [](N_Vector x, N_Vector, N_Vector, N_Vector z) { N_VAbs(x, z); },
            [](N_Vector, N_Vector, N_Vector w, N_Vector z) { N_VInv(w, z); },
            [](N_Vector x, N_Vector, N_Vector, N_Vector z) { N_VAddConst(x, 0.5, z); },
        };
        for (const auto& op : unary) {
            op(xs, ys, ws, zs);
            op(xr, yr, wr, zr);
            expect_close(zs, zr, "operation");
        }
        EXPECT_NEAR(N_VWrmsNorm(xs, ws), N_VWrmsNorm(xr, wr), 4e-16 * N_VWrmsNorm(xr, wr));

        double c[3] = {0.5, -2.0, 1.5};
        N_Vector in_s[3] = {xs, ys, ws}, in_r[3] = {xr, yr, wr};
        N_VLinearCombination(3, c, in_s, zs);
        N_VLinearCombination(3, c, in_r, zr);
        expect_close(zs, zr, "linear combination");

        N_Vector out_s[2] = {N_VClone(xs), N_VClone(xs)}, out_r[2] = {N_VClone(xr), N_VClone(xr)};
        for (N_Vector v : {out_s[0], out_s[1], out_r[0], out_r[1]}) vectors.push_back(v);
        N_VScaleAddMulti(2, c, xs, in_s + 1, out_s);
        N_VScaleAddMulti(2, c, xr, in_r + 1, out_r);
        expect_close(out_s[0], out_r[0], "scale-add-multi 0");
        expect_close(out_s[1], out_r[1], "scale-add-multi 1");
    }
}

TEST_F(SundialsParts, SmallDenseSolverSolvesLikeTheDenseOne) {
    test::Sampler sampler(11);
    SUNLinearSolver small = small_dense_solver(4, context);
    ASSERT_NE(small, nullptr);
    EXPECT_EQ(small_dense_solver(3, context), nullptr);
    SUNMatrix a = SUNDenseMatrix(4, 4, context);
    N_Vector b = vector(false, sampler), x = vector(false, sampler), r = vector(false, sampler);
    SUNLinearSolver dense = SUNLinSol_Dense(x, a, context);
    SUNMatrix a_copy = SUNDenseMatrix(4, 4, context);
    for (int trial = 0; trial < 200; ++trial) {
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) SM_ELEMENT_D(a, i, j) = sampler.uniform(-1.0, 1.0) + (i == j ? (trial % 2 ? 0.0 : 3.0) : 0.0);
        for (int i = 0; i < 4; ++i) NV_Ith_S(b, i) = sampler.uniform(-1.0, 1.0);
        SUNMatCopy(a, a_copy);
        ASSERT_EQ(SUNLinSolSetup(small, a), sundials_compat::success);
        ASSERT_EQ(SUNLinSolSolve(small, a, x, b, 0.0), sundials_compat::success);
        // The residual of the solution, and the same solve by SUNDIALS' dense LU (which factors in place).
        SUNMatMatvec(a, x, r);
        N_VLinearSum(1.0, r, -1.0, b, r);
        ASSERT_EQ(SUNLinSolSetup(dense, a_copy), sundials_compat::success);
        N_Vector x_dense = N_VClone(x);
        vectors.push_back(x_dense);
        ASSERT_EQ(SUNLinSolSolve(dense, a_copy, x_dense, b, 0.0), sundials_compat::success);
        const double size = N_VMaxNorm(x);
        EXPECT_LT(N_VMaxNorm(r), 1e-13 * std::max(1.0, size));
        N_VLinearSum(1.0, x, -1.0, x_dense, r);
        EXPECT_LT(N_VMaxNorm(r), 1e-10 * std::max(1.0, size)) << "trial " << trial;
    }
    // A singular matrix is a recoverable failure (CVODE then retries with a smaller step).
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) SM_ELEMENT_D(a, i, j) = j == 2 ? 0.0 : 1.0 + i * j;
    EXPECT_EQ(SUNLinSolSetup(small, a), SUNLS_LUFACT_FAIL);
    SUNLinSolFree(dense);
    SUNLinSolFree(small);
    SUNMatDestroy(a_copy);
    SUNMatDestroy(a);
}

// Sizes other than the arm's 4 take SUNDIALS' dense solver: y' = A y with A = [[-0.1, 2, 0], [-2, -0.1, 0],
// [0, 0, -3]] (a decaying rotation and a decay), whose solution is known in closed form.
class LinearOde : public OdeSystem {
public:
    int size() const override { return 3; }
    void rhs(double, const double* y, double* ydot) override {
        ydot[0] = -0.1 * y[0] + 2.0 * y[1];
        ydot[1] = -2.0 * y[0] - 0.1 * y[1];
        ydot[2] = -3.0 * y[2];
    }
};

TEST(CvodeIntegrator, OtherSizesMatchTheClosedForm) {
    for (auto method : {CvodeIntegrator::Method::bdf, CvodeIntegrator::Method::adams}) {
        LinearOde ode;
        CvodeIntegrator integrator(ode, method, 1e-10, 1e-12);
        const double y0[3] = {1.0, 0.5, 2.0};
        integrator.reset(0.0, y0);
        double y[3], t = 0.0;
        for (double t_out : {0.5, 1.0, 2.0, 4.0}) {
            ASSERT_EQ(integrator.advance(t_out, t, y), CvodeIntegrator::Outcome::reached);
            const double decay = std::exp(-0.1 * t), c = std::cos(2.0 * t), s = std::sin(2.0 * t);
            EXPECT_NEAR(y[0], decay * (c * y0[0] + s * y0[1]), 1e-8) << t;
            EXPECT_NEAR(y[1], decay * (-s * y0[0] + c * y0[1]), 1e-8) << t;
            EXPECT_NEAR(y[2], std::exp(-3.0 * t) * y0[2], 1e-8) << t;
        }
        EXPECT_GT(integrator.stats().steps, 50);
    }
}

// y' = y^2, y(0) = 1: y = 1 / (1 - t) blows up at t = 1, where CVODE's steps shrink until t + h = t
// (its warnings, mxhnil of them) and then fail.
class BlowUp : public OdeSystem {
public:
    int size() const override { return 1; }
    void rhs(double, const double* y, double* ydot) override { ydot[0] = y[0] * y[0]; }
};

// A failing CVode call throws, naming the call and CVODE's own message; SUNDIALS prints nothing on the way
// (on 6 its messages go to the CVODE object's handler; on 7 the context's default handler would log the
// error to stderr and its default logger the warnings to stdout).
TEST(CvodeIntegrator, FailuresNameTheCallAndPrintNothing) {
    const auto failure = [](CvodeIntegrator& integrator, double t_out) {
        const double y0[1] = {1.0};
        integrator.reset(0.0, y0);
        double y[1], t = 0.0;
        testing::internal::CaptureStdout();
        testing::internal::CaptureStderr();
        std::string what;
        try {
            integrator.advance(t_out, t, y);
        } catch (const std::runtime_error& e) {
            what = e.what();
        }
        std::fflush(stdout);
        std::fflush(stderr);
        const std::string out = testing::internal::GetCapturedStdout(), err = testing::internal::GetCapturedStderr();
        EXPECT_EQ(out, "");
        EXPECT_EQ(err, "");
        return what;
    };
    BlowUp ode;
    CvodeIntegrator integrator(ode, CvodeIntegrator::Method::bdf, 1e-10, 1e-12);
    const std::string singular = failure(integrator, 2.0);
    EXPECT_EQ(singular.rfind("CVode failed with flag -", 0), 0u) << singular;
    EXPECT_NE(singular.find(": At t = "), std::string::npos) << singular;  // CVODE's message, t near 1

    integrator.set_max_steps(5);  // the next reset applies it
    const std::string steps = failure(integrator, 0.99);
    EXPECT_EQ(steps.rfind("CVode failed with flag " + std::to_string(CV_TOO_MUCH_WORK), 0), 0u) << steps;
    EXPECT_NE(steps.find("mxstep steps taken before reaching tout"), std::string::npos) << steps;
}

}  // namespace
}  // namespace scarasim
