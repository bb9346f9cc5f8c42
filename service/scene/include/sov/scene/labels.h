#pragma once
// \brief The per-pixel scene labels of a frame, as the simulator writes them in gt/labels/<t>.png
// and `sovd replay --labels-dir` writes what segmentation found: uint16, one value a pixel of the
// left rectified image at the input size.

#include <cstdint>

namespace sov::scene {

inline constexpr std::uint16_t kLabelNone = 0;        ///< sky, no depth, or not labelled
inline constexpr std::uint16_t kLabelGround = 65535;  ///< the ground surface
/// Any other value is the id of the object the pixel belongs to (SceneObject::id, 1..65534).
inline constexpr std::uint16_t kMaxObjectLabel = 65534;

}  // namespace sov::scene
