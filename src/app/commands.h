// The subcommands of `halfway`: each registers its options and returns the action to run.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace halfway::app {

using Action = std::function<int()>; // returns the exit code

// Each adds its subcommand to `app` and sets `action` when the subcommand is chosen.
void addRenderCommand(CLI::App& app, Action& action);
void addDevicesCommand(CLI::App& app, Action& action);
void addCompareCommand(CLI::App& app, Action& action);
void addValidateCommand(CLI::App& app, Action& action);
void addGalleryCommand(CLI::App& app, Action& action);
void addWindowCommand(CLI::App& app, Action& action);
void addBenchCommand(CLI::App& app, Action& action);
void addProbeCommand(CLI::App& app, Action& action);
void addShaderNamesCommand(CLI::App& app, Action& action);
void addExerciseCommand(CLI::App& app, Action& action);

} // namespace halfway::app
