// What differs between SUNDIALS 6.x (Debian 12: 6.4.1) and 7.x for the parts of SUNDIALS that scarasim
// uses, chosen by SUNDIALS_VERSION_MAJOR; private to src/sim and the tests of its SUNDIALS parts.
//
//   6.x                                          7.x
//   realtype (sunrealtype since 6.0)             sunrealtype only (realtype: sundials_types_deprecated.h)
//   SUNContext_Create(void* comm = NULL, ...)    SUNContext_Create(SUNComm comm = SUN_COMM_NULL, ...)
//   struct _SUNContext                           struct SUNContext_
//   SUNLS_SUCCESS (sundials_linearsolver.h)      SUN_SUCCESS (sundials_errors.h); SUNLS_* failures stay
//   CVodeSetErrHandlerFn: one handler a          SUNContext_PushErrHandler: a stack of SUNErrHandlerFn a
//     CVODE object, which receives CVODE's         context, all called, the default one (bottom) printing
//     errors and warnings; nothing printed         to stderr; CVODE's warnings go to the context's
//                                                   SUNLogger, whose default prints them to stdout
#pragma once

#include "scarasim/sim/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_types.h>

#if SUNDIALS_VERSION_MAJOR >= 7
#include <sundials/sundials_errors.h>
#include <sundials/sundials_logger.h>
#endif

#include <stdexcept>
#include <string>
#include <type_traits>

#if SUNDIALS_VERSION_MAJOR < 6 || SUNDIALS_VERSION_MAJOR > 7
#error "scarasim builds with SUNDIALS 6.x and 7.x (found SUNDIALS_VERSION " SUNDIALS_VERSION ")"
#endif

namespace scarasim::sundials_compat {

/// SUNDIALS' real type; scarasim's callbacks take double.
using real = sunrealtype;
static_assert(std::is_same_v<real, double>, "scarasim needs SUNDIALS built with double precision");

/// The objects behind SUNDIALS' handle types (their struct names differ between versions).
using ContextObject = std::remove_pointer_t<SUNContext>;
using VectorObject = std::remove_pointer_t<N_Vector>;
using MatrixObject = std::remove_pointer_t<SUNMatrix>;
using LinearSolverObject = std::remove_pointer_t<SUNLinearSolver>;

/// What a SUNDIALS operation returns on success: SUNLS_SUCCESS on 6, SUN_SUCCESS on 7 (both 0). Custom
/// linear-solver and fused vector operations return it; positive SUNLS_* codes are recoverable failures.
#if SUNDIALS_VERSION_MAJOR >= 7
inline constexpr int success = SUN_SUCCESS;
#else
inline constexpr int success = SUNLS_SUCCESS;
#endif

/// Throws IntegratorFailure naming the SUNDIALS call when its flag is negative (a failure); `detail`
/// (the message SUNDIALS reported, if any) is appended.
inline void check_flag(int flag, const char* call, const std::string& detail = {}) {
    if (flag < 0)
        throw IntegratorFailure(std::string(call) + " failed with flag " + std::to_string(flag) +
                                 (detail.empty() ? "" : ": " + detail));
}

template <typename T>
T* check_pointer(T* pointer, const char* call) {
    if (pointer == nullptr) throw IntegratorFailure(std::string(call) + " returned no object");
    return pointer;
}

/// SUNContext_Create without a communicator (scarasim is serial).
inline int create_context(SUNContext* context) {
#if SUNDIALS_VERSION_MAJOR >= 7
    return SUNContext_Create(SUN_COMM_NULL, context);
#else
    return SUNContext_Create(nullptr, context);
#endif
}

/// Where SUNDIALS' error and warning messages go instead of the terminal: the last one is kept, to be
/// named in the exception of the call that failed ("CVODE/CVode: <message>" on 6, "CVode: <message>"
/// on 7, where the module is not reported). Listen to the context right after creating it and to each
/// CVODE object right after CVodeCreate; it must outlive the context (declare it before the owner of the
/// context). On 7 it owns a logger writing to /dev/null: CVODE's warnings were the handler's on 6, and
/// the default logger would print them to stdout.
class MessageRecorder {
public:
    MessageRecorder() = default;
    MessageRecorder(const MessageRecorder&) = delete;
    MessageRecorder& operator=(const MessageRecorder&) = delete;
    ~MessageRecorder() {
#if SUNDIALS_VERSION_MAJOR >= 7
        SUNLogger_Destroy(&logger_);
#endif
    }

    /// On 7: the context's error handlers (the default one logs to stderr) replaced by one recording here,
    /// and its logger by one whose warnings go to /dev/null (errors no longer reach a logger). On 6
    /// nothing: the context has no handler.
    void listen_to(SUNContext context) {
#if SUNDIALS_VERSION_MAJOR >= 7
        check_flag(SUNContext_ClearErrHandlers(context), "SUNContext_ClearErrHandlers");
        check_flag(SUNContext_PushErrHandler(context, &MessageRecorder::on_error, this), "SUNContext_PushErrHandler");
        if (!logger_) {
            SUNLogger logger = nullptr;
            check_flag(SUNLogger_Create(SUN_COMM_NULL, 0, &logger), "SUNLogger_Create");
            logger_ = logger;
            check_flag(SUNLogger_SetWarningFilename(logger_, "/dev/null"), "SUNLogger_SetWarningFilename");
        }
        check_flag(SUNContext_SetLogger(context, logger_), "SUNContext_SetLogger");
#else
        (void)context;
#endif
    }

    /// On 6: CVODE's handler, which receives its errors and warnings. On 7 nothing: CVODE reports to the
    /// context's handlers.
    void listen_to_cvode(void* cvode_mem) {
#if SUNDIALS_VERSION_MAJOR >= 7
        (void)cvode_mem;
#else
        check_flag(CVodeSetErrHandlerFn(cvode_mem, &MessageRecorder::on_cvode_error, this), "CVodeSetErrHandlerFn");
#endif
    }

    /// The last message reported, empty if none.
    const std::string& last() const { return last_; }

private:
#if SUNDIALS_VERSION_MAJOR >= 7
    static void on_error(int /*line*/, const char* function, const char* /*file*/, const char* message,
                         SUNErrCode /*code*/, void* self, SUNContext /*context*/) {
        try {  // called from C: nothing may propagate (an allocation failure loses the message)
            static_cast<MessageRecorder*>(self)->last_ = std::string(function ? function : "?") + ": " + (message ? message : "");
        } catch (...) {
        }
    }
    SUNLogger logger_ = nullptr;
#else
    static void on_cvode_error(int /*code*/, const char* module, const char* function, char* message, void* self) {
        try {  // called from C: nothing may propagate (an allocation failure loses the message)
            static_cast<MessageRecorder*>(self)->last_ = std::string(module) + "/" + function + ": " + message;
        } catch (...) {
        }
    }
#endif
    std::string last_;
};

}  // namespace scarasim::sundials_compat
