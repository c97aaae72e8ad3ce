// `halfway devices`: the Vulkan physical devices, and whether halfway can use each.
#include <cstdio>

#include "app/commands.h"
#include "base/error.h"
#include "vk/context.h"

namespace halfway::app {

void addDevicesCommand(CLI::App& app, Action& action) {
    CLI::App* command = app.add_subcommand("devices", "List the Vulkan devices halfway can use");
    command->callback([&action] {
        action = [] {
            auto devices = vk::listDevices();
            if (devices.empty())
                throwDevice(
                    "no Vulkan device found (Debian: mesa-vulkan-drivers provides lavapipe)");
            bool anyUsable = false;
            for (const auto& d : devices) {
                std::printf("%s\n  type: %s, Vulkan %s, driver: %s\n  %s\n", d.name.c_str(),
                            d.type.c_str(), vk::versionString(d.apiVersion).c_str(),
                            d.driver.c_str(),
                            d.usable ? "usable" : ("not usable: lacks " + d.missing).c_str());
                anyUsable = anyUsable || d.usable;
            }
            if (!anyUsable) throwDevice("no listed device has what halfway needs");
            return 0;
        };
    });
}

} // namespace halfway::app
