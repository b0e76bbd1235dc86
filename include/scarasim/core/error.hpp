// The exceptions of scarasim and the one mapping from an exception to what the user is told.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>

namespace scarasim {

/// An error about one place of the user's input: the file, the line and the key it is about (each may
/// be unknown: "", 0, ""). `what()` reads "file:line: key: message", leaving out the unknown parts.
/// The algorithms throw it with the key as the task format names it ("motion[2].to",
/// "robot.links[1].mass") and no file; the task reader then places it in the file (Task::locate).
class LocatedError : public std::runtime_error {
public:
    LocatedError(std::string key, std::string message, std::string file, int line);

    const std::string& key() const { return key_; }
    const std::string& message() const { return message_; }
    const std::string& file() const { return file_; }
    int line() const { return line_; }

private:
    std::string key_, message_, file_;
    int line_;
};

/// Bad usage or bad input (exit code 2).
class InputError : public LocatedError {
public:
    InputError(std::string key, std::string message, std::string file = {}, int line = 0)
        : LocatedError(std::move(key), std::move(message), std::move(file), line) {}

    /// The same error located in `file` at `line` (line 0: unknown), keeping an already known place.
    InputError located(const std::string& file, int line) const;
};

/// A task that is valid but cannot be done (exit code 1): unreachable target, limit violated,
/// integrator failure.
class TaskFailure : public LocatedError {
public:
    explicit TaskFailure(std::string message) : LocatedError({}, std::move(message), {}, 0) {}
    TaskFailure(std::string key, std::string message, std::string file = {}, int line = 0)
        : LocatedError(std::move(key), std::move(message), std::move(file), line) {}
};

/// Outputs that could not be written (exit code 1): disk full, an I/O error, a folder that cannot be
/// created. A bad output *argument* (a path that is not a folder, say) is an InputError instead.
class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// What an exception means for the user: the exit code (2 bad input, 1 cannot be done or could not be
/// written), the status word of batch.csv ("invalid" for exit 2, "failed" for 1) and the message. The
/// one mapping from exceptions to exit codes: run, check, batch and the CLI use it. Anything that is
/// not one of the types above is a bug of scarasim's and reads "internal error: ...".
struct ErrorOutcome {
    int exit_code = 1;
    const char* status = "failed";
    std::string message;
};
ErrorOutcome outcome_of(const std::exception_ptr& error);

/// "file:line: key: message", leaving out the parts that are unknown ("" or line 0).
std::string located_message(const std::string& file, int line, const std::string& key, const std::string& message);

/// `text` safe to print on a terminal or into a text file: control characters (a terminal's escape
/// sequences among them) as \xNN; tab and line feed kept.
std::string printable(const std::string& text);

/// Formats a double for messages: shortest form that reads back to the same value (for what the user
/// wrote).
std::string format_number(double value);
/// A computed value for messages, to `digits` significant digits: "0.05" rather than "0.04999999999999999".
std::string format_significant(double value, int digits = 6);

}  // namespace scarasim
