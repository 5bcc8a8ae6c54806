#pragma once
// Overlays drawn over a rendered picture: the simulated time, the LLAMA statement running, the
// wrist force bars, and contact markers (predicted: yellow rings, observed: red dots) with their
// legend. Drawn in pixels with the embedded font (renders/font.h), after the 3-D picture.

#include <string>
#include <vector>

#include "renders/camera.h"
#include "renders/image.h"
#include "renders/snapshot.h"

namespace lama::render {

struct OverlayOptions {
  bool time = true;       // "t = 1.250 s", top left
  bool statement = true;  // the LLAMA statement, bottom, up to two lines
  bool forces = true;     // force bars, top right (when the snapshot has forces)
  bool contacts = true;   // contact markers (when the snapshot has any), with a legend
  std::string title;      // drawn under the time when not empty (the scenario, the camera)
  // Force bars span +-full scale; longer readings are clipped and marked by an arrow head.
  double force_full_scale_n = 5.0;
  double torque_full_scale_nm = 0.1;
  int text_scale =
      0;  // whole pixels per font pixel; 0: from the height (1 up to 359, 2 up to 599, ...)
};

// Empty when valid, else what is wrong.
std::string Validate(const OverlayOptions& options);

// The text scale used for a picture `height` pixels high.
int TextScale(const OverlayOptions& options, int height);

// Splits `text` (any whitespace, newlines included, counts as one space) into at most `max_lines`
// lines of at most `max_chars` characters, breaking between words where it can; when the text
// does not fit, the last line ends with "...".
std::vector<std::string> WrapText(const std::string& text, int max_chars, int max_lines);

void DrawOverlays(Image* image, const RenderSnapshot& snapshot, const View& view,
                  const OverlayOptions& options);

}  // namespace lama::render
