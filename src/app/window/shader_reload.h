// A learner's shader recompiled when its file is saved, off the render thread. A thread waits on
// inotify for the files' folders (an editor saves by writing the file in place or by renaming a
// new file over it; a watch on the file itself would lose it at the first rename), compiles
// the files as `--fragment` and `--vertex` do (glslang, the names check, the relocation) and
// leaves the result for the render thread, which takes it between frames. Nothing reads the disk
// on the render thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "render/file_shading.h"
#include "render/forward_shading.h"

namespace halfway::app {

// One compile after a save.
struct ShaderReload {
    int serial = 0; // 1 for the first save seen, then one more a compile
    // When the save was seen, and how long the compile took.
    std::chrono::steady_clock::time_point seen;
    double glslangMs = 0; // glslang's compiles
    double compileMs = 0; // everything: the compiles, the names check, the relocation
    // The new shading, or the compile's messages (FILE:LINE: message, a line each).
    std::shared_ptr<const render::ForwardShading> shading;
    std::vector<std::string> errors;
};

class ShaderReloader {
  public:
    // Watches the files' folders from now on. Throws Error(Internal) when inotify cannot.
    ShaderReloader(render::ShaderFiles files, render::ShaderLibrary library);
    ~ShaderReloader(); // stops and joins the thread
    ShaderReloader(const ShaderReloader&) = delete;
    ShaderReloader& operator=(const ShaderReloader&) = delete;

    // The newest finished compile not taken yet; never waits. Saves in quick succession may
    // make one compile (the last one's contents).
    std::optional<ShaderReload> take();
    // Blocks until a compile finishes that was not taken (tests), or `timeout` passes.
    std::optional<ShaderReload> waitFor(std::chrono::milliseconds timeout);

  private:
    void run();

    render::ShaderFiles files_;
    render::ShaderLibrary library_;
    int inotify_ = -1, stop_ = -1; // the inotify descriptor, and an eventfd that ends run()
    std::vector<std::pair<int, std::string>> watched_; // watch descriptor, file name in its folder
    std::mutex mutex_;
    std::condition_variable done_;
    std::optional<ShaderReload> result_;
    int serial_ = 0;
    std::thread thread_;
};

} // namespace halfway::app
