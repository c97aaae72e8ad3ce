// `halfway shader-names`: the names a learner's shader is fed by (render/shader_names.h).
#include <cstdio>

#include "app/commands.h"
#include "render/shader_names.h"

namespace halfway::app {

void addShaderNamesCommand(CLI::App& app, Action& action) {
    CLI::App* command = app.add_subcommand(
        "shader-names", "Print the names your shader is fed by: attributes, varyings, uniforms, "
                        "constants (docs/your-shader.md)");
    command->callback([&action] {
        action = [] {
            std::fputs(render::namesTable().c_str(), stdout);
            return 0;
        };
    });
}

} // namespace halfway::app
