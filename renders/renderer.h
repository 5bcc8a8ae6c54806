#pragma once
// The offscreen renderer: draws a RenderSnapshot of a scene into an RGBA image with OpenGL on
// OSMesa (llvmpipe; no X server, no GPU). The context and the scene's meshes are created once,
// so a run renders frame after frame at the cost of the drawing alone.
//
// What is drawn (docs/rendering.md): the table with an inch grid, the vise's pedestal and its two
// jaws (turned by vry, opened by vg), fixtures, the hand's wrist and fingers (placed by x, y, z,
// rz, opened by g) and every present part in its own color with its holes cut out. With
// `cutaway`, each part that has holes is cut by a vertical plane through its center facing the
// camera, and the cut faces are capped and hatched, so that a pin inside a hole can be seen.
// Overlays (renders/overlay.h) are drawn last.
//
// Determinism: the same snapshot, options and camera give the same pixels on the same machine.
// A renderer owns an OpenGL context: use it from one thread at a time.

#include <memory>
#include <string>

#include "engine/model/robot_model.h"
#include "engine/model/scene_model.h"
#include "renders/camera.h"
#include "renders/image.h"
#include "renders/overlay.h"
#include "renders/render_scene.h"
#include "renders/snapshot.h"

namespace lama::render {

struct RenderOptions {
  int width = 640;   // pixels
  int height = 480;  // pixels
  int samples = 4;   // multisample anti-aliasing: 0 (off), 2 or 4
  int cylinder_sides = kDefaultCylinderSides;
  bool cutaway = true;
  OverlayOptions overlays;
};

// Empty when valid, else what is wrong ("width must be within [16, 4096]").
std::string Validate(const RenderOptions& options);

class Renderer {
 public:
  // The models must outlive the renderer. `robot` may be null (no hand is drawn). Throws
  // InternalError for invalid options (check them with Validate first) and std::runtime_error
  // when no OpenGL context can be created.
  Renderer(const SceneModel& scene, const RobotModel* robot, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The picture of `snapshot` through `camera`, overlays included (options().overlays).
  Image Render(const RenderSnapshot& snapshot, const CameraOptions& camera);
  // The view Render used for this snapshot and camera (for projecting points onto the picture).
  View ViewFor(const RenderSnapshot& snapshot, const CameraOptions& camera) const;

  const RenderOptions& options() const;
  const RenderScene& scene() const;
  std::string gl_renderer() const;  // the OpenGL renderer's name, e.g. "llvmpipe (...)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lama::render
