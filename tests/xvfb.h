// A private Xvfb for a window test suite: started and stopped by the test itself.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

extern char** environ;

namespace halfway::test {

// -displayfd lets the server pick a free display number and say which, so parallel test
// processes never race for the same one. display() is empty when it did not start.
class Xvfb {
  public:
    // `extra`: more arguments, e.g. "-extension MIT-SHM" for a server that shares no memory.
    explicit Xvfb(std::vector<std::string> extra = {}) {
        int fds[2];
        if (pipe(fds) != 0) return;
        std::string fd = std::to_string(fds[1]);
        std::vector<const char*> argv = {"Xvfb", "-displayfd",   fd.c_str(),  "-screen",
                                         "0",    "1280x1024x24", "-nolisten", "tcp"};
        for (const auto& arg : extra)
            argv.push_back(arg.c_str());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addclose(&actions, fds[0]);
        // Xvfb's chatter would drown the test's own messages.
        posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
        int rc = posix_spawnp(&pid_, "Xvfb", &actions, nullptr, const_cast<char**>(argv.data()),
                              environ);
        posix_spawn_file_actions_destroy(&actions);
        close(fds[1]);
        if (rc != 0) {
            pid_ = -1;
            close(fds[0]);
            return;
        }
        std::string number;
        char c;
        while (read(fds[0], &c, 1) == 1 && c != '\n')
            number += c; // written once it listens
        close(fds[0]);
        if (!number.empty()) display_ = ":" + number;
    }
    ~Xvfb() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
        }
    }
    Xvfb(const Xvfb&) = delete;
    Xvfb& operator=(const Xvfb&) = delete;
    const std::string& display() const { return display_; }

  private:
    pid_t pid_ = -1;
    std::string display_;
};

} // namespace halfway::test
