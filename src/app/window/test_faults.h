// The window command's hidden --test-faults option: faults the window's tests inject into the
// presenter (docs/testing.md). Not for users; `halfway window --help` does not list it.
#pragma once

#include <string>

#include "present/presenter.h"

namespace halfway::app {

// "out-of-date=FRAME[,FRAME...];acquire-error=FRAME", either part optional; empty: no faults.
// A malformed value is a usage error naming --test-faults.
present::TestFaults parseTestFaults(const std::string& text);

} // namespace halfway::app
