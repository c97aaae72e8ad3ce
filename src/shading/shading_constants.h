// The one mapping from the scene's settings to shaders/shading.h's constants: the renderer's
// specialization constants and the CPU reference's shading both come from here.
#pragma once

#include "scene/scene.h"
#include "shading.h"

namespace halfway::shading {

inline int specularConstant(scene::SpecularModel model) {
    return model == scene::SpecularModel::Phong ? kSpecularPhong : kSpecularBlinnPhong;
}

inline int attenuationConstant(scene::Attenuation attenuation) {
    switch (attenuation) {
    case scene::Attenuation::None:
        return kAttenuationNone;
    case scene::Attenuation::Inverse:
        return kAttenuationInverse;
    case scene::Attenuation::InverseSquare:
        break;
    }
    return kAttenuationInverseSquare;
}

// What the fragment shader writes: only `shader` encodes there (srgb: the attachment does,
// compute: the gamma pass does, off: nothing does).
inline int encodeConstant(scene::GammaMode gamma) {
    return gamma == scene::GammaMode::Shader ? kEncodeShader : kEncodeNone;
}

inline int transferConstant(scene::Transfer transfer) {
    switch (transfer) {
    case scene::Transfer::Power:
        return kTransferPower;
    case scene::Transfer::SrgbSqrt:
        return kTransferSrgbSqrt;
    case scene::Transfer::SrgbPoly:
        return kTransferSrgbPoly;
    case scene::Transfer::SrgbNear:
        return kTransferSrgbNear;
    case scene::Transfer::Srgb:
        break;
    }
    return kTransferSrgb;
}

// The curve a transfer aims at: the fast sRGB approximations are judged against exact sRGB.
inline int targetTransferConstant(scene::Transfer transfer) {
    return transfer == scene::Transfer::Power ? kTransferPower : kTransferSrgb;
}

// The decode an approximation aims at: after-filter is judged against the hardware decode's
// meaning, filter(srgb⁻¹(texel)) with the exact curve.
inline scene::TextureDecode targetTextureDecode(scene::TextureDecode decode) {
    return decode == scene::TextureDecode::AfterFilter ? scene::TextureDecode::Hardware : decode;
}

} // namespace halfway::shading
