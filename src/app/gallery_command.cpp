// `halfway gallery` (being written).
#include "app/commands.h"
#include "base/error.h"

namespace halfway::app {

void addGalleryCommand(CLI::App& app, Action& action) {
    CLI::App* command = app.add_subcommand("gallery", "(not yet available)");
    command->allow_extras();
    command->callback([&action] { action = [] () -> int { throwInput("gallery: not implemented yet"); }; });
}

} // namespace halfway::app
