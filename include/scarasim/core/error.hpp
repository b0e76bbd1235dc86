// The one exception type for bad input: it carries the file, line and key it is about.
#pragma once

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

/// Formats a double for messages: shortest form that reads back to the same value.
std::string format_number(double value);

}  // namespace scarasim
