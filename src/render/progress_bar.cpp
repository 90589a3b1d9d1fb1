#include "render/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace ears {

ProgressBar::ProgressBar() : enabled_(isatty(fileno(stderr)) != 0) {}

void ProgressBar::update(const PassProgress& p) {
    if (!enabled_) return;
    double fraction = 0;
    if (p.passesPlanned > 0) fraction = double(p.passesDone) / p.passesPlanned;
    if (p.budgetSeconds > 0) fraction = std::max(fraction, p.seconds / p.budgetSeconds);
    fraction = std::clamp(fraction, 0.0, 1.0);
    const int width = 40;
    const int filled = int(fraction * width);
    std::string bar(size_t(filled), '#');
    bar.resize(size_t(width), '.');
    const double eta = fraction > 0 ? p.seconds * (1 - fraction) / fraction : 0;
    std::fprintf(stderr, "\r[%s] %5.1f%%  %d spp  %.1f s elapsed, %.1f s left ", bar.c_str(),
                 100 * fraction, p.passesDone, p.seconds, eta);
    std::fflush(stderr);
    drawn_ = true;
}

void ProgressBar::finish() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
}

}  // namespace ears
