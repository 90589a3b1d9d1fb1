// Mitsuba XML scene loading (0.5/0.6 camelCase and 3.x snake_case dialects).
#pragma once

#include <map>
#include <memory>
#include <string>

#include "scene/scene.h"

namespace ears {

struct LoadOptions {
    // `-D name=value` on the command line: overrides <default> values.
    std::map<std::string, std::string> defines;
    // Film size override (the CLI's --res); 0 keeps the scene's. Drops any crop window.
    int filmWidth = 0, filmHeight = 0;
};

// Loads, builds and returns the scene. Throws InputError with file, line and element.
std::unique_ptr<Scene> loadScene(const std::string& path, const LoadOptions& options = {});
// Same, for XML held in memory; relative paths resolve against `baseDir`. `virtualName`
// is used in messages in place of a file name.
std::unique_ptr<Scene> loadSceneFromString(const std::string& xml, const std::string& baseDir,
                                           const LoadOptions& options = {},
                                           const std::string& virtualName = "<string>");

}  // namespace ears
