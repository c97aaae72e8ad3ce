// `halfway exercise`: the lecture as exercises (docs/exercises.md). `list` names them, `start`
// writes one's starter shader, `check` grades a learner's shader against the reference on every
// case and names the likely mistake.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/exercise/exercises.h"
#include "app/exercise/grader.h"
#include "app/output_paths.h"
#include "base/error.h"
#include "image/image.h"

namespace halfway::app {
namespace {

namespace fs = std::filesystem;

struct ExerciseArgs {
    std::string name, directory = ".", diff, device;
    std::vector<std::string> files;
    bool json = false, verbose = false;
    double timeout = RenderOptions::kDefaultTimeout;
};

int runList() {
    for (const exercise::Exercise& e : exercise::exercises())
        std::printf("%-12s %s\n%-12s   (%s)\n", e.name.c_str(), e.task.c_str(), "",
                    e.lesson.c_str());
    return 0;
}

int runStart(const ExerciseArgs& args) {
    const exercise::Exercise& e = exercise::find(args.name);
    const fs::path target = fs::path(args.directory) / (e.name + ".fs");
    std::error_code ec;
    if (!fs::is_directory(args.directory, ec)) throwInput(args.directory + ": not a folder");
    if (fs::exists(target, ec))
        throwInput(target.string() + ": already exists; halfway does not overwrite a learner's "
                                     "file (move it, or start in another folder)");
    image::writeFile(target, exercise::fileText(exercise::starterFile(e)));
    std::printf("%s: the exercise %s: %s\n", target.c_str(), e.name.c_str(), e.task.c_str());
    std::printf("check it with: halfway exercise check %s %s\n", e.name.c_str(), target.c_str());
    return 0;
}

int runCheck(const ExerciseArgs& args) {
    const exercise::Exercise& e = exercise::find(args.name);
    if (!args.diff.empty()) {
        checkExtension("--diff", args.diff, {".png"});
        if (args.files.size() > 1) throwInput("--diff: for one shader at a time");
    }
    if (!(std::isfinite(args.timeout) && args.timeout > 0))
        throwInput("--timeout: must be a number of seconds > 0");
    // Every file compiles before anything is rendered: a bad one stops the run with nothing said.
    std::vector<std::shared_ptr<const render::ForwardShading>> shadings;
    for (const std::string& file : args.files)
        shadings.push_back(loadFileShading({.fragment = fs::path(file)}, args.verbose));
    vk::Context context = openDevice(args.device, {});
    context.frameTimeoutSeconds = args.timeout;
    exercise::Grader grader(context, e,
                            {.cache = exercise::defaultCacheDirectory(), .verbose = args.verbose});
    bool all = true;
    for (std::size_t i = 0; i < args.files.size(); ++i) {
        context.frameTimeoutCause = "the shader " + args.files[i];
        const exercise::Verdict verdict = grader.grade(shadings[i]);
        all = all && verdict.pass;
        if (args.json) // one object a line, a line a file
            std::printf("%s\n", grader.json(verdict, args.files[i])
                                    .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                                    .c_str());
        else
            for (const std::string& line : grader.describe(verdict, args.files[i]))
                std::printf("%s\n", line.c_str());
        if (!args.diff.empty()) image::writePng(args.diff, grader.heatMaps(verdict));
    }
    if (int code = validationExit(context); code != 0) return code;
    return all ? 0 : int(ExitCode::OverTolerance);
}

} // namespace

void addExerciseCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<ExerciseArgs>();
    CLI::App* command = app.add_subcommand(
        "exercise", "The lecture as exercises: a shader of yours graded against the reference");
    command->require_subcommand(1);
    CLI::App* list = command->add_subcommand("list", "Name every exercise and what it teaches");
    list->callback([&action] { action = [] { return runList(); }; });

    CLI::App* start =
        command->add_subcommand("start", "Write an exercise's starter shader, DIR/NAME.fs");
    start->add_option("name", args->name, "The exercise (halfway exercise list)")->required();
    start->add_option("dir", args->directory, "The folder to write it in [.]");
    start->callback([args, &action] { action = [args] { return runStart(*args); }; });

    CLI::App* check = command->add_subcommand(
        "check", "Grade your shader on the exercise's cases; exit 0 pass, 4 fail, 2 bad shader");
    check->add_option("name", args->name, "The exercise (halfway exercise list)")->required();
    check->add_option("files", args->files, "Your fragment shader (or several, each graded)")
        ->required();
    check->add_option("--diff", args->diff,
                      "Write every case's display-code error as a PNG heat map, one below the "
                      "other, FILE.png (compare's palette)");
    check->add_flag("--json", args->json, "Print each file's verdict as a JSON object, one a line");
    check->add_option("--device", args->device,
                      "Use the first Vulkan device whose name contains NAME");
    addTimeoutOption(*check, args->timeout);
    check->add_flag("--verbose", args->verbose,
                    "Say on stderr the compile times and whether the mistakes and the envelopes "
                    "came from the cache");
    check->callback([args, &action] { action = [args] { return runCheck(*args); }; });
}

} // namespace halfway::app
