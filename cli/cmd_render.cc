// lama render FILE [--out FILE.png] [--camera overview|closeup] [--size WxH] ...: draws a scene or
// a scenario at rest (every part at its nominal placement) offscreen and writes a PNG.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/model/loader.h"
#include "renders/png_io.h"
#include "renders/renderer.h"

namespace lama::cli {
namespace {

struct RenderCliOptions {
  std::string file;
  std::string out;
  std::string camera = "overview";
  std::string size = "640x480";
  std::string robot;
  std::vector<double> focus;
  std::optional<double> azimuth_deg, elevation_deg, field_in;
  int samples = 4;
  bool no_cutaway = false;
  bool no_overlays = false;
  std::string title;
};

[[noreturn]] void Bad(const std::string& flag, const std::string& message) {
  throw InputError(SourceLocation{flag, 0, 0}, message);
}

// "640x480" (or "640X480") to pixels.
std::pair<int, int> ParseSize(const std::string& text) {
  const std::size_t x = text.find_first_of("xX");
  auto number = [](const std::string& digits, int* out) {
    if (digits.empty() || digits.size() > 5) return false;
    for (char c : digits) {
      if (c < '0' || c > '9') return false;
    }
    *out = std::stoi(digits);
    return true;
  };
  int w = 0, h = 0;
  if (x == std::string::npos || !number(text.substr(0, x), &w) || !number(text.substr(x + 1), &h)) {
    Bad("--size", "expected WIDTHxHEIGHT in pixels, such as 640x480, got '" + text + "'");
  }
  return {w, h};
}

int RunRender(const RenderCliOptions& opt) {
  render::RenderOptions ro;
  std::tie(ro.width, ro.height) = ParseSize(opt.size);
  ro.samples = opt.samples;
  ro.cutaway = !opt.no_cutaway;
  if (opt.no_overlays) {
    ro.overlays.time = ro.overlays.statement = ro.overlays.forces = ro.overlays.contacts = false;
  }
  if (const std::string p = render::Validate(ro); !p.empty()) {
    Bad(p.rfind("samples", 0) == 0 ? "--samples" : "--size", p);
  }

  const std::optional<render::CameraKind> kind = render::CameraKindFromString(opt.camera);
  if (!kind) Bad("--camera", "expected overview or closeup, got '" + opt.camera + "'");
  render::CameraOptions cam = *kind == render::CameraKind::kOverview
                                  ? render::CameraOptions::Overview()
                                  : render::CameraOptions::Closeup();
  if (opt.azimuth_deg) cam.azimuth = Degrees(*opt.azimuth_deg);
  if (opt.elevation_deg) cam.elevation = Degrees(*opt.elevation_deg);
  if (opt.field_in) cam.field = *opt.field_in;
  if (!opt.focus.empty()) cam.target_T = Eigen::Vector3d(opt.focus[0], opt.focus[1], opt.focus[2]);
  if (const std::string p = render::Validate(cam); !p.empty()) {
    Bad(p.rfind("elevation", 0) == 0  ? "--elevation"
        : p.rfind("close-up", 0) == 0 ? "--field"
                                      : "--camera",
        p);
  }

  AnyModel model = LoadAny(opt.file);
  SceneModel scene;
  std::optional<RobotModel> robot;
  std::string name = std::filesystem::path(opt.file).stem().string();
  if (auto* s = std::get_if<Scenario>(&model)) {
    scene = s->scene;
    robot = s->robot;
    if (!s->name.empty()) name = s->name;
  } else if (auto* sc = std::get_if<SceneModel>(&model)) {
    scene = std::move(*sc);
  } else {
    throw InputError(SourceLocation{opt.file, 0, 0},
                     "expected a scene or a scenario to render, got a robot file");
  }
  if (!opt.robot.empty()) robot = LoadRobot(opt.robot);
  if (!robot) {
    std::cerr
        << "note: no robot (give --robot FILE, or render a scenario): the hand is not drawn\n";
  }
  ro.overlays.title = opt.title.empty() ? fmt::format("{} - {}", name, opt.camera) : opt.title;
  if (opt.no_overlays) ro.overlays.title.clear();

  const std::string out = opt.out.empty() ? name + ".png" : opt.out;
  const auto t0 = std::chrono::steady_clock::now();
  render::Renderer renderer(scene, robot ? &*robot : nullptr, ro);
  const render::Image image =
      renderer.Render(render::InitialSnapshot(scene, robot ? &*robot : nullptr), cam);
  render::WritePng(out, image);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << fmt::format("wrote {} ({}x{}, {} camera, {:.2f} s)\n", out, image.width,
                           image.height, opt.camera, s);
  return kExitOk;
}

}  // namespace

void RegisterRender(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<RenderCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw a scene or scenario at rest offscreen (OSMesa, no display needed) and write a PNG");
  cmd->add_option("FILE", opt->file, "scene or scenario YAML file")->required();
  cmd->add_option("--out,-o", opt->out, "PNG file to write (default: NAME.png)");
  cmd->add_option("--camera", opt->camera,
                  "overview (the whole cell) or closeup (the insertion: between the part in the "
                  "vise and the part in the hand)")
      ->capture_default_str();
  cmd->add_option("--size", opt->size, "picture size WIDTHxHEIGHT in pixels")
      ->capture_default_str();
  cmd->add_option("--robot", opt->robot,
                  "robot file for the hand (a scenario names its own; a scene draws no hand "
                  "without it)");
  cmd->add_option("--focus", opt->focus, "camera target X Y Z in T (inches)")->expected(3);
  cmd->add_option("--azimuth", opt->azimuth_deg,
                  "camera direction about T's z, from +x towards +y (deg; overview -60, "
                  "closeup -75)");
  cmd->add_option("--elevation", opt->elevation_deg,
                  "camera height above T's xy plane (deg; overview 32, closeup 15)");
  cmd->add_option("--field", opt->field_in,
                  "closeup: width framed at the target (in, default 1.4)");
  cmd->add_option("--samples", opt->samples, "anti-aliasing samples: 0 (off), 2 or 4")
      ->capture_default_str();
  cmd->add_flag("--no-cutaway", opt->no_cutaway,
                "draw parts with holes whole instead of cut open through their center");
  cmd->add_flag("--no-overlays", opt->no_overlays, "no time, title or other text");
  cmd->add_option("--title", opt->title, "text under the time (default: NAME - CAMERA)");
  cmd->callback([run, opt] { *run = [opt] { return RunRender(*opt); }; });
}

}  // namespace lama::cli
