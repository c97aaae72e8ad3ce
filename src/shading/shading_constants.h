// The scene's settings as shaders/shading.h's constants, for the renderer's specialization
// constants and the CPU reference alike: each is its row's `constant` in scene/settings.h.
#pragma once

#include "scene/scene.h"
#include "shading.h"

namespace halfway::shading {

inline int specularConstant(scene::SpecularModel model) {
    return scene::constant(model);
}
inline int attenuationConstant(scene::Attenuation attenuation) {
    return scene::constant(attenuation);
}
// What the fragment shader writes: it encodes only when the gamma mode says so.
inline int encodeConstant(scene::GammaMode gamma) {
    return scene::constant(gamma);
}
inline int transferConstant(scene::Transfer transfer) {
    return scene::constant(transfer);
}
inline int viewConstant(scene::View view) {
    return scene::constant(view);
}

// The curve a transfer aims at: the fast sRGB approximations are judged against exact sRGB.
inline int targetTransferConstant(scene::Transfer transfer) {
    return scene::constant(scene::target(transfer));
}

// The decode an approximation aims at: after-filter is judged against the hardware decode's
// meaning, filter(srgb⁻¹(texel)) with the exact curve.
inline scene::TextureDecode targetTextureDecode(scene::TextureDecode decode) {
    return scene::target(decode);
}

} // namespace halfway::shading
