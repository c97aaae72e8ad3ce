// The scene's enumerations as shaders/shading.h's constants, for the renderer and the reference.
#pragma once

#include "scene/scene.h"
#include "shading.h"

namespace halfway::shading {

inline int transferConstant(scene::Transfer transfer) {
    switch (transfer) {
    case scene::Transfer::Power:
        return kTransferPower;
    case scene::Transfer::SrgbSqrt:
        return kTransferSrgbSqrt;
    case scene::Transfer::SrgbPoly:
        return kTransferSrgbPoly;
    case scene::Transfer::Srgb:
        break;
    }
    return kTransferSrgb;
}

// The curve a transfer aims at: the fast sRGB approximations are judged against exact sRGB.
inline int targetTransferConstant(scene::Transfer transfer) {
    return transfer == scene::Transfer::Power ? kTransferPower : kTransferSrgb;
}

} // namespace halfway::shading
