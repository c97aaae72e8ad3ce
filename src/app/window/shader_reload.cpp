// The reload thread: inotify on the folders, a short settle after the first event, the compile.
#include "app/window/shader_reload.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "base/error.h"

namespace halfway::app {
namespace {

namespace fs = std::filesystem;

// Editors write a save as several events (a truncate and writes, or a new file then a rename):
// the compile waits until the folder has been quiet this long, so it reads the whole file.
constexpr int kSettleMs = 15;

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    for (std::size_t at = 0; at <= text.size();) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        if (end > at) out.push_back(text.substr(at, end - at));
        at = end + 1;
    }
    return out;
}

} // namespace

ShaderReloader::ShaderReloader(render::ShaderFiles files, render::ShaderLibrary library)
    : files_(std::move(files)), library_(std::move(library)) {
    inotify_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    stop_ = eventfd(0, EFD_CLOEXEC);
    if (inotify_ < 0 || stop_ < 0)
        throwIo(std::string("cannot watch the shader files (inotify): ") + std::strerror(errno));
    for (const auto& file : {files_.vertex, files_.fragment}) {
        if (!file) continue;
        const fs::path folder = file->has_parent_path() ? file->parent_path() : fs::path(".");
        const int wd = inotify_add_watch(inotify_, folder.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO);
        if (wd < 0)
            throwIo(folder.string() + ": cannot be watched (inotify): " + std::strerror(errno));
        watched_.push_back({wd, file->filename().string()});
    }
    thread_ = std::thread([this] { run(); });
}

ShaderReloader::~ShaderReloader() {
    const std::uint64_t one = 1;
    if (write(stop_, &one, sizeof one) < 0) {
        // The eventfd cannot fail to take one increment; the thread is joined regardless.
    }
    if (thread_.joinable()) thread_.join();
    close(inotify_);
    close(stop_);
}

void ShaderReloader::run() {
    std::array<pollfd, 2> fds = {pollfd{inotify_, POLLIN, 0}, pollfd{stop_, POLLIN, 0}};
    alignas(inotify_event) std::array<char, 4096> buffer;
    for (;;) {
        bool seenOurs = false;
        std::chrono::steady_clock::time_point seen;
        // Wait for an event naming one of the files, then for the folder to settle.
        for (int timeout = -1;;) {
            if (poll(fds.data(), fds.size(), timeout) < 0 && errno != EINTR) return;
            if (fds[1].revents) return;
            if (!fds[0].revents) break; // settled
            for (ssize_t n; (n = read(inotify_, buffer.data(), buffer.size())) > 0;)
                for (ssize_t at = 0; at < n;) {
                    const auto* event = reinterpret_cast<const inotify_event*>(buffer.data() + at);
                    for (const auto& [wd, name] : watched_)
                        if (event->wd == wd && event->len && name == event->name) {
                            if (!seenOurs) seen = std::chrono::steady_clock::now();
                            seenOurs = true;
                        }
                    at += ssize_t(sizeof(inotify_event) + event->len);
                }
            if (seenOurs) timeout = kSettleMs;
        }
        ShaderReload reload{.seen = seen};
        const auto start = std::chrono::steady_clock::now();
        try {
            render::FileProgram program = render::compileFiles(files_, library_);
            reload.glslangMs = program.glslangMs + program.vertexGlslangMs;
            reload.shading = render::fileShading(std::move(program));
        } catch (const Error& e) {
            reload.errors = lines(e.what());
        } catch (const std::exception& e) {
            reload.errors = {std::string("the compile failed: ") + e.what()};
        }
        reload.compileMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::lock_guard lock(mutex_);
        reload.serial = ++serial_;
        result_ = std::move(reload);
        done_.notify_all();
    }
}

std::optional<ShaderReload> ShaderReloader::take() {
    std::lock_guard lock(mutex_);
    return std::exchange(result_, std::nullopt);
}

std::optional<ShaderReload> ShaderReloader::waitFor(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    done_.wait_for(lock, timeout, [this] { return result_.has_value(); });
    return std::exchange(result_, std::nullopt);
}

} // namespace halfway::app
