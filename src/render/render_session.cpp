#include "render/render_session.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "core/log.h"
#include "render/integrator.h"
#include "render/progress_bar.h"
#include "render/render_report.h"
#include "rrs/policy.h"
#include "scene/scene.h"

namespace ears {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

std::unique_ptr<RrsPolicy> makePolicy(const std::string& name, int rrDepth) {
    const std::string n = lower(name);
    if (n == "none" || n == "norr") return std::make_unique<NoRrsPolicy>();
    if (n == "classic" || n == "classicrr") return std::make_unique<ClassicRrPolicy>(rrDepth);
    throw InputError("unknown RRS method '" + name + "' (expected one of: " + rrsNamesHelp() + ")");
}

}  // namespace

std::string rrsNamesHelp() { return "none, classic (authors' names: noRR, classicRR)"; }

SessionResult runRenderSession(const Scene& scene, const SessionOptions& options,
                               const std::atomic<bool>* cancel) {
    const IntegratorSettings& is = scene.integrator;
    const std::string rrsName = options.rrs.value_or(is.rrsStrategy);
    const int rrDepth = options.rrDepth.value_or(is.rrDepth);
    std::unique_ptr<RrsPolicy> policy = makePolicy(rrsName, rrDepth);

    PathSettings ps;
    ps.maxDepth = options.maxDepth.value_or(is.maxDepth);
    ps.hideEmitters = is.hideEmitters;
    // A scene without media never runs medium code: the surface integrator serves it even
    // when the file asks for volpath. Media force the volumetric integrator, whatever the
    // file says (a surface integrator would silently ignore them).
    const std::string requested = lower(options.integrator.value_or(is.type));
    if (requested != "path" && requested != "volpath" && requested != "volpathmis" &&
        requested != "recursive_path")
        throw InputError("unknown integrator '" + requested +
                         "' (expected path, volpath, volpathmis or recursive_path)");
    std::unique_ptr<Integrator> integrator = scene.hasMedia()
                                                 ? makeVolPathIntegrator(scene, *policy, ps)
                                                 : makePathIntegrator(scene, *policy, ps);

    RenderBudget budget;
    if (options.seconds) budget.seconds = *options.seconds;
    if (options.spp) budget.spp = *options.spp;
    if (!options.seconds && !options.spp) budget.spp = scene.sampler.sampleCount;
    if (budget.spp < 0) throw InputError("--spp must be positive");
    if (budget.seconds < 0) throw InputError("--time must be positive");

    SessionResult result;
    result.film = std::make_unique<Film>(scene.film.regionWidth(), scene.film.regionHeight(),
                                         options.auxiliary);
    PassOptions pass;
    pass.seed = options.seed;
    pass.auxiliary = options.auxiliary;
    ProgressBar bar;
    ProgressCallback progress;
    if (options.progress) progress = [&bar](const PassProgress& p) { bar.update(p); };
    result.run = renderPasses(scene, *integrator, *result.film, budget, pass, cancel, progress);
    bar.finish();

    ReportContext ctx;
    ctx.sceneFile = scene.sourceFile;
    ctx.integrator = integrator->name();
    ctx.rrs = policy->name();
    ctx.threads = options.threads;
    ctx.seed = options.seed;
    result.stats = renderStatistics(*result.film, result.run, ctx);
    if (result.run.counters.nonFiniteSamples > 0)
        logWarning(std::to_string(result.run.counters.nonFiniteSamples) +
                   " camera samples were NaN or infinite and were discarded");
    return result;
}

}  // namespace ears
