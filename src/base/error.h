// The one error type of halfway: a message and the contract's exit code, thrown and caught in main.
#pragma once

#include <stdexcept>
#include <string>

namespace halfway {

// Exit codes of the command line (docs/cli.md, "Exit codes").
enum class ExitCode : int {
    Ok = 0,
    Internal = 1, // internal or I/O failure, or a validation-layer message
    BadInput = 2, // bad usage, scene, texture or SPIR-V input
    NoDevice = 3, // no usable Vulkan device, no display, a missing feature
    OverTolerance = 4,
    NotChecked = 5, // validate: a module uses what the linked SPIRV-Tools does not know
    Timeout = 6,    // a frame did not finish within --timeout (a shader that never ends)
};

class Error : public std::runtime_error {
  public:
    Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
    ExitCode code() const { return code_; }

  private:
    ExitCode code_;
};

// Shorthands for the common classes; the message should name the file and the problem.
[[noreturn]] inline void throwInput(const std::string& message) {
    throw Error(ExitCode::BadInput, message);
}
[[noreturn]] inline void throwIo(const std::string& message) {
    throw Error(ExitCode::Internal, message);
}
[[noreturn]] inline void throwDevice(const std::string& message) {
    throw Error(ExitCode::NoDevice, message);
}

} // namespace halfway
