// `halfway compare` (being written).
#include "app/commands.h"
#include "base/error.h"

namespace halfway::app {

void addCompareCommand(CLI::App& app, Action& action) {
    CLI::App* command = app.add_subcommand("compare", "(not yet available)");
    command->allow_extras();
    command->callback([&action] { action = [] () -> int { throwInput("compare: not implemented yet"); }; });
}

} // namespace halfway::app
