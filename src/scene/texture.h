// Textures: RGB values looked up by surface uv.
#pragma once

#include <memory>

#include "core/rgb.h"
#include "core/vec.h"

namespace ears {

class Texture {
public:
    virtual ~Texture() = default;
    virtual Rgb eval(Vec2 uv) const = 0;
    // Mean value over the uv domain (used for albedo estimates and light power).
    virtual Rgb mean() const = 0;
    virtual bool isConstant() const { return false; }
};

class ConstantTexture final : public Texture {
public:
    explicit ConstantTexture(Rgb value) : value_(value) {}
    Rgb eval(Vec2) const override { return value_; }
    Rgb mean() const override { return value_; }
    bool isConstant() const override { return true; }

private:
    Rgb value_;
};

using TextureRef = std::shared_ptr<const Texture>;

}  // namespace ears
