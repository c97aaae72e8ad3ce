// `halfway validate` (being written).
#include "app/commands.h"
#include "base/error.h"

namespace halfway::app {

void addValidateCommand(CLI::App& app, Action& action) {
    CLI::App* command = app.add_subcommand("validate", "(not yet available)");
    command->allow_extras();
    command->callback([&action] { action = [] () -> int { throwInput("validate: not implemented yet"); }; });
}

} // namespace halfway::app
