#pragma once
// The colors of every drawn thing (docs/rendering.md lists them). Linear RGB in [0, 1].

#include <cstddef>

#include "renders/image.h"
#include "renders/part_mesh.h"

namespace lama::render::palette {

// Scene part i gets kParts[i % size]: orange, sky blue, green, magenta, yellow, teal, ...
// The piston task's rod, pin and piston are parts 0, 1, 2 of scenes/enya15_parts.yaml.
inline constexpr Color3 kParts[] = {
    {0.96f, 0.55f, 0.13f},  // orange
    {0.30f, 0.68f, 1.00f},  // sky blue
    {0.42f, 0.80f, 0.33f},  // green
    {0.86f, 0.38f, 0.80f},  // magenta
    {0.95f, 0.85f, 0.25f},  // yellow
    {0.25f, 0.80f, 0.75f},  // teal
    {0.90f, 0.35f, 0.35f},  // red
    {0.65f, 0.55f, 0.95f},  // violet
};
inline Color3 PartColor(std::size_t part_index) {
  return kParts[part_index % (sizeof(kParts) / sizeof(kParts[0]))];
}
// Hole walls are the part's color darkened by this factor, so holes read as cavities.
inline constexpr float kHoleShade = 0.62f;
// Cut faces (cutaway) are the part's color lightened towards white by this much, hatched with the
// color darkened by kHatchShade.
inline constexpr float kCapLighten = 0.25f;
inline constexpr float kHatchShade = 0.55f;

inline constexpr Color3 kTable = {0.70f, 0.68f, 0.64f};
inline constexpr Color3 kTableGrid = {0.58f, 0.56f, 0.52f};  // 1 in grid on the table top
inline constexpr Color3 kViseJaw = {0.38f, 0.43f, 0.52f};
inline constexpr Color3 kVisePedestal = {0.30f, 0.32f, 0.37f};
inline constexpr Color3 kFixture = {0.55f, 0.50f, 0.43f};
inline constexpr Color3 kWrist = {0.28f, 0.29f, 0.32f};
inline constexpr Color3 kFinger = {0.50f, 0.22f, 0.20f};
inline constexpr Color3 kBackgroundTop = {0.16f, 0.18f, 0.22f};
inline constexpr Color3 kBackgroundBottom = {0.40f, 0.43f, 0.48f};

// Overlays (8-bit, with opacity).
inline constexpr Rgba kText = {245, 245, 245, 255};
inline constexpr Rgba kPanel = {0, 0, 0, 150};  // translucent backing of text and bars
inline constexpr Rgba kBarPositive = {90, 200, 255, 255};
inline constexpr Rgba kBarNegative = {255, 150, 60, 255};
inline constexpr Rgba kBarAxis = {200, 200, 200, 255};
inline constexpr Rgba kPredicted = {255, 225, 40, 255};  // predicted contacts: yellow rings
inline constexpr Rgba kObserved = {255, 40, 90, 255};    // observed contacts: red dots
inline constexpr Rgba kMarkerOutline = {0, 0, 0, 220};

}  // namespace lama::render::palette
