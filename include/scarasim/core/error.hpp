// The one exception type for bad input: it carries the file, line and key it is about.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>

namespace scarasim {

/// Bad usage or bad input (exit code 2). `what()` reads "file:line: key: message", leaving out
/// the parts that are unknown.
class InputError : public std::runtime_error {
public:
    InputError(std::string key, std::string message, std::string file = {}, int line = 0);

    const std::string& key() const { return key_; }
    const std::string& message() const { return message_; }
    const std::string& file() const { return file_; }
    int line() const { return line_; }

    /// The same error located in `file` at `line` (line 0: unknown), keeping an already known place.
    InputError located(const std::string& file, int line) const;

private:
    static std::string format(const std::string& key, const std::string& message,
                              const std::string& file, int line);
    std::string key_, message_, file_;
    int line_;
};

/// A task that is valid but cannot be done (exit code 1): unreachable target, limit violated,
/// integrator failure.
class TaskFailure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Outputs that could not be written (exit code 1): disk full, an I/O error, a folder that cannot be
/// created. A bad output *argument* (a path that is not a folder, say) is an InputError instead.
class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// What an exception means for the user: the exit code (2 bad input, 1 cannot be done or could not be
/// written), the status word of summary.json and batch.csv ("invalid" for exit 2, "failed" for 1) and
/// the message. The one mapping from exceptions to exit codes: run, check, batch and the CLI use it.
/// Anything that is not one of the types above is a bug of scarasim's and reads "internal error: ...".
struct ErrorOutcome {
    int exit_code = 1;
    const char* status = "failed";
    std::string message;
};
ErrorOutcome outcome_of(const std::exception_ptr& error);

/// Formats a double for messages: shortest form that reads back to the same value.
std::string format_number(double value);

}  // namespace scarasim
