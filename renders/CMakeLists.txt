# renders/: offscreen rendering, video and reports (issue #9).
# OSMesa gives OpenGL without an X server or a GPU (Mesa's llvmpipe); link it alone, not -lGL too.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)

lama_library(lama_render
  SOURCES image.cc png_io.cc font.cc part_mesh.cc snapshot.cc camera.cc render_scene.cc
          gl_context.cc overlay.cc renderer.cc progress.cc frame_sink.cc
          frame_recorder.cc video_writer.cc report.cc
  DEPS lama_model lama_robot fmt::fmt
  PRIVATE_DEPS PkgConfig::OSMESA PkgConfig::LIBPNG)
