// A one-line progress bar on stderr, redrawn in place; silent when stderr is not a terminal.
#pragma once

#include "render/render_loop.h"

namespace ears {

class ProgressBar {
public:
    ProgressBar();
    void update(const PassProgress& p);
    void finish();

private:
    bool enabled_;
    bool drawn_ = false;
};

}  // namespace ears
