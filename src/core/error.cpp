#include "scarasim/core/error.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <new>

namespace scarasim {

LocatedError::LocatedError(std::string key, std::string message, std::string file, int line)
    : std::runtime_error(located_message(file, line, key, message)),
      key_(std::move(key)),
      message_(std::move(message)),
      file_(std::move(file)),
      line_(line) {}

InputError InputError::located(const std::string& file, int line) const {
    return InputError(key(), message(), this->file().empty() ? file : this->file(), this->line() > 0 ? this->line() : line);
}

std::string located_message(const std::string& file, int line, const std::string& key, const std::string& message) {
    std::string out;
    if (!file.empty()) {
        out += file;
        if (line > 0) out += ":" + std::to_string(line);
        out += ": ";
    }
    if (!key.empty()) out += key + ": ";
    return out + message;
}

ErrorOutcome outcome_of(const std::exception_ptr& error) {
    try {
        std::rethrow_exception(error);
    } catch (const InputError& e) {
        return {2, "invalid", e.what()};
    } catch (const TaskFailure& e) {
        return {1, "failed", e.what()};
    } catch (const OutputError& e) {
        return {1, "failed", e.what()};
    } catch (const std::bad_alloc&) {
        return {1, "failed", "out of memory"};
    } catch (const std::exception& e) {
        return {1, "failed", std::string("internal error: ") + e.what()};
    } catch (...) {
        return {1, "failed", "internal error: unknown exception"};
    }
}

std::string format_number(double value) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    char buffer[32];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::string printable(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (unsigned char c : text) {
        if ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7f) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\x%02X", c);
            out += escaped;
        } else {
            out += static_cast<char>(c);
        }
    }
    return out;
}

std::string format_significant(double value, int digits) {
    if (!std::isfinite(value)) return format_number(value);
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    return buffer;
}

}  // namespace scarasim
