#include "renders/renderer.h"

#include <GL/gl.h>

#include <cmath>

#include "engine/common/error.h"
#include "renders/gl_context.h"
#include "renders/palette.h"

namespace lama::render {

std::string Validate(const RenderOptions& o) {
  if (o.width < 16 || o.width > 4096) return "width must be within [16, 4096] pixels";
  if (o.height < 16 || o.height > 4096) return "height must be within [16, 4096] pixels";
  if (o.samples != 0 && o.samples != 1 && o.samples != 2 && o.samples != 4) {
    return "samples must be 0, 2 or 4";
  }
  if (o.cylinder_sides < 8 || o.cylinder_sides > 512) {
    return "cylinder sides must be within [8, 512]";
  }
  return Validate(o.overlays);
}

namespace {

// A display list drawing a mesh with its per-vertex normals and colors.
GLuint CompileMesh(const Mesh& mesh) {
  const GLuint list = glGenLists(1);
  glNewList(list, GL_COMPILE);
  if (mesh.vertex_count() > 0) {
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, mesh.positions.data());
    glNormalPointer(GL_FLOAT, 0, mesh.normals.data());
    glColorPointer(3, GL_FLOAT, 0, mesh.colors.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(mesh.vertex_count()));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
  }
  glEndList();
  return list;
}

// Column-major 4x4 of a rigid transform, as glMultMatrixd wants it.
void MultTransform(const RigidTransform& X) {
  const Eigen::Matrix4d m = X.ToIsometry().matrix();
  glMultMatrixd(m.data());
}

void DrawAt(const RigidTransform& X, GLuint list) {
  glPushMatrix();
  MultTransform(X);
  glCallList(list);
  glPopMatrix();
}

// Diagonal hatching (window-aligned, 8 pixels apart) for cut faces.
const GLubyte* HatchPattern() {
  static GLubyte pattern[128];
  static const bool init = [] {
    for (int y = 0; y < 32; ++y) {
      std::uint32_t row = 0;
      for (int x = 0; x < 32; ++x) {
        if (((x + y) % 8) == 0) row |= 1u << (31 - x);
      }
      for (int b = 0; b < 4; ++b) pattern[y * 4 + b] = static_cast<GLubyte>(row >> (24 - 8 * b));
    }
    return true;
  }();
  (void)init;
  return pattern;
}

Color3 Lighten(const Color3& c, float k) {
  return {c[0] + (1 - c[0]) * k, c[1] + (1 - c[1]) * k, c[2] + (1 - c[2]) * k};
}

}  // namespace

struct Renderer::Impl {
  RenderOptions options;
  RenderScene scene;
  GlContext gl;
  GLuint table_list = 0, fixed_list = 0, jaw_list = 0, wrist_list = 0, finger_list = 0;
  std::vector<GLuint> part_lists;
  double camera_fov_y = 0.5;  // of the frame being drawn

  Impl(const SceneModel& s, const RobotModel* robot, const RenderOptions& o)
      : options(o),
        scene(BuildRenderScene(s, robot, o.cylinder_sides)),
        gl(o.width, o.height, o.samples > 1 ? o.samples : 0) {
    gl.BeginFrame();
    table_list = CompileMesh(scene.table);
    fixed_list = CompileMesh(scene.fixed);
    jaw_list = CompileMesh(scene.jaw);
    wrist_list = CompileMesh(scene.wrist);
    finger_list = CompileMesh(scene.finger);
    for (const PartGeometry& p : scene.parts) part_lists.push_back(CompileMesh(p.mesh));
  }

  void SetUpState() {
    glViewport(0, 0, options.width, options.height);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    const GLfloat specular[] = {0.25f, 0.25f, 0.25f, 1.0f};
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40.0f);
    const GLfloat ambient[] = {0.30f, 0.30f, 0.32f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
    // Lights fixed to the camera (eye coordinates): a key light from the upper left and a dim
    // fill from the right, so that faces keep their shading whatever the view.
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    const GLfloat key_dir[] = {-0.35f, 0.55f, 0.76f, 0.0f};
    const GLfloat key_diffuse[] = {0.72f, 0.72f, 0.70f, 1.0f};
    const GLfloat key_specular[] = {0.6f, 0.6f, 0.6f, 1.0f};
    glLightfv(GL_LIGHT0, GL_POSITION, key_dir);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, key_specular);
    const GLfloat fill_dir[] = {0.7f, -0.1f, 0.7f, 0.0f};
    const GLfloat fill_diffuse[] = {0.25f, 0.25f, 0.28f, 1.0f};
    const GLfloat none[] = {0, 0, 0, 1};
    glLightfv(GL_LIGHT1, GL_POSITION, fill_dir);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
    glLightfv(GL_LIGHT1, GL_SPECULAR, none);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
  }

  void DrawBackground() {
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glDisable(GL_CULL_FACE);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glBegin(GL_QUADS);
    glColor3fv(palette::kBackgroundBottom.data());
    glVertex2f(-1, -1);
    glVertex2f(1, -1);
    glColor3fv(palette::kBackgroundTop.data());
    glVertex2f(1, 1);
    glVertex2f(-1, 1);
    glEnd();
  }

  // The grid as thin quads on the table top, each piece about a pixel wide at its distance (thin
  // lines are unreliable with llvmpipe's multisampling: steep ones vanish).
  void DrawGrid(const View& view) {
    const double pixel_per_distance = 2 * std::tan(camera_fov_y / 2) / options.height;
    glDisable(GL_LIGHTING);
    glColor3fv(palette::kTableGrid.data());
    glBegin(GL_QUADS);
    for (const Eigen::Vector4d& seg : scene.grid_segments) {
      const Eigen::Vector3d a(seg[0], seg[1], 0), b(seg[2], seg[3], 0);
      const double w = 0.6 * pixel_per_distance * (view.eye_T - (a + b) / 2).norm();
      const Eigen::Vector3d side =
          Eigen::Vector3d::UnitZ().cross(b - a).normalized() * w;  // in the table plane
      const Eigen::Vector3d corners[] = {a - side, b - side, b + side, a + side};
      for (const Eigen::Vector3d& p : corners) {
        glVertex3d(p.x(), p.y(), p.z());
      }
    }
    glEnd();
    glEnable(GL_LIGHTING);
  }

  // Draws part `index` cut by the vertical plane through its center that faces the eye: the far
  // half is drawn, and the cut is capped where the plane lies inside the material, found by the
  // parity of the clipped surface along each pixel's ray (stencil bit `bit`).
  void DrawCutPart(std::size_t index, const RigidTransform& X_TP, const View& view, GLuint bit) {
    const PartGeometry& g = scene.parts[index];
    const Eigen::Vector3d c_T = X_TP * g.center_P;
    Eigen::Vector3d n = view.eye_T - c_T;
    n.z() = 0;
    if (n.norm() < 1e-9) n = -view.Forward();
    n.normalize();
    // Keep the points with n . (p - c) <= 0; glClipPlane keeps a x + b y + c z + d >= 0.
    const GLdouble plane[] = {-n.x(), -n.y(), -n.z(), n.dot(c_T)};
    glClipPlane(GL_CLIP_PLANE0, plane);  // in T: the modelview is the view matrix here
    glEnable(GL_CLIP_PLANE0);
    DrawAt(X_TP, part_lists[index]);

    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_FALSE);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_LIGHTING);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(bit);
    glStencilFunc(GL_ALWAYS, 0, bit);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
    DrawAt(X_TP, part_lists[index]);
    glDisable(GL_CLIP_PLANE0);

    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glStencilMask(0);
    glStencilFunc(GL_EQUAL, bit, bit);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    // The cap: a square in the plane, larger than the part.
    Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::UnitZ());
    if (e1.norm() < 1e-9) e1 = Eigen::Vector3d::UnitX();
    e1.normalize();
    const Eigen::Vector3d e2 = n.cross(e1).normalized();
    const double r = g.radius * 1.5 + 0.01;
    auto quad = [&] {
      glBegin(GL_QUADS);
      glNormal3d(n.x(), n.y(), n.z());
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        const Eigen::Vector3d p = c_T + r * (a * e1 + b * e2);
        glVertex3d(p.x(), p.y(), p.z());
      }
      glEnd();
    };
    const Color3 cap = Lighten(g.color, palette::kCapLighten);
    glColor3fv(cap.data());
    quad();
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_POLYGON_STIPPLE);
    glPolygonStipple(HatchPattern());
    const Color3 hatch = {g.color[0] * palette::kHatchShade, g.color[1] * palette::kHatchShade,
                          g.color[2] * palette::kHatchShade};
    glColor3fv(hatch.data());
    quad();
    glDisable(GL_POLYGON_STIPPLE);
    glDepthFunc(GL_LESS);
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_CULL_FACE);
  }

  Image Render(const RenderSnapshot& s, const CameraOptions& camera) {
    gl.BeginFrame();
    SetUpState();
    // glClear honours the write masks: open them all first.
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glStencilMask(0xFF);
    glClearStencil(0);
    glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    DrawBackground();

    const View view = ViewFor(s, camera);
    camera_fov_y = camera.fov_y;
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(view.projection.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(view.view.data());
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glEnable(GL_LIGHTING);

    // The table pushed back a little in depth, so that the grid drawn on its top face wins.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glCallList(table_list);
    glDisable(GL_POLYGON_OFFSET_FILL);
    DrawGrid(view);
    glCallList(fixed_list);

    auto axis = [&s](Axis a) { return s.axes[static_cast<std::size_t>(a)]; };
    if (scene.vise) {
      const RigidTransform X_TV = scene.vise->X_TV(axis(Axis::kVRY));
      for (int side : {-1, 1}) DrawAt(X_TV * scene.vise->X_V_jaw(side, axis(Axis::kVG)), jaw_list);
    }
    if (scene.hand) {
      const RigidTransform X_TH = HandPose(s.axes);
      DrawAt(X_TH, wrist_list);
      for (int side : {-1, 1}) {
        DrawAt(X_TH * scene.hand->X_H_finger(side, axis(Axis::kG)), finger_list);
      }
    }
    GLuint next_bit = 1;
    for (std::size_t i = 0; i < scene.parts.size() && i < s.parts.size(); ++i) {
      if (!s.parts[i].present) continue;
      if (options.cutaway && scene.parts[i].has_holes) {
        if (next_bit > 0x80) {
          glStencilMask(0xFF);
          glClear(GL_STENCIL_BUFFER_BIT);
          next_bit = 1;
        }
        DrawCutPart(i, s.parts[i].X_TP, view, next_bit);
        next_bit <<= 1;
      } else {
        DrawAt(s.parts[i].X_TP, part_lists[i]);
      }
    }
    Image image = gl.EndFrame();
    DrawOverlays(&image, s, view, options.overlays);
    return image;
  }

  View ViewFor(const RenderSnapshot& s, const CameraOptions& camera) const {
    return ResolveView(camera, scene.framing, s.focus_T,
                       static_cast<double>(options.width) / options.height);
  }
};

Renderer::Renderer(const SceneModel& scene, const RobotModel* robot, const RenderOptions& options) {
  const std::string problem = Validate(options);
  LAMA_CHECK_MSG(problem.empty(), problem);
  impl_ = std::make_unique<Impl>(scene, robot, options);
}

Renderer::~Renderer() = default;

Image Renderer::Render(const RenderSnapshot& snapshot, const CameraOptions& camera) {
  const std::string problem = Validate(camera);
  LAMA_CHECK_MSG(problem.empty(), problem);
  return impl_->Render(snapshot, camera);
}

View Renderer::ViewFor(const RenderSnapshot& snapshot, const CameraOptions& camera) const {
  return impl_->ViewFor(snapshot, camera);
}

const RenderOptions& Renderer::options() const { return impl_->options; }
const RenderScene& Renderer::scene() const { return impl_->scene; }
std::string Renderer::gl_renderer() const { return impl_->gl.renderer(); }

}  // namespace lama::render
