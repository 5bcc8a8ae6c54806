#include "renders/overlay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "renders/font.h"
#include "renders/palette.h"

namespace lama::render {

std::string Validate(const OverlayOptions& o) {
  if (!(o.force_full_scale_n > 0 && std::isfinite(o.force_full_scale_n))) {
    return "force full scale must be a positive force";
  }
  if (!(o.torque_full_scale_nm > 0 && std::isfinite(o.torque_full_scale_nm))) {
    return "torque full scale must be a positive torque";
  }
  if (o.text_scale < 0 || o.text_scale > 16) return "text scale must be within [0, 16]";
  return {};
}

int TextScale(const OverlayOptions& o, int height) {
  if (o.text_scale > 0) return o.text_scale;
  return std::max(1, (height + 120) / 240);
}

std::vector<std::string> WrapText(const std::string& text, int max_chars, int max_lines) {
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string w; in >> w;) words.push_back(w);
  std::vector<std::string> lines;
  if (words.empty() || max_chars <= 0 || max_lines <= 0) return lines;
  const std::size_t width = static_cast<std::size_t>(max_chars);
  std::string line;
  std::size_t i = 0;
  bool truncated = false;
  while (i < words.size()) {
    std::string w = words[i];
    if (line.empty() && w.size() > width) {
      // A word longer than a line is broken.
      line = w.substr(0, width);
      words[i] = w.substr(width);
    } else if (line.empty()) {
      line = w;
      ++i;
    } else if (line.size() + 1 + w.size() <= width) {
      line += " " + w;
      ++i;
    } else {
      lines.push_back(line);
      line.clear();
      if (static_cast<int>(lines.size()) == max_lines) {
        truncated = true;
        break;
      }
      continue;
    }
  }
  if (!truncated && !line.empty()) {
    if (static_cast<int>(lines.size()) < max_lines) {
      lines.push_back(line);
    } else {
      truncated = true;
    }
  }
  if (truncated && !lines.empty()) {
    std::string& last = lines.back();
    if (last.size() + 3 > width) last = last.substr(0, width > 3 ? width - 3 : 0);
    while (!last.empty() && last.back() == ' ') last.pop_back();
    last += "...";
  }
  return lines;
}

namespace {

// A panel of text lines with a translucent backing.
void DrawTextPanel(Image* image, int x, int y, const std::vector<std::string>& lines, int scale) {
  if (lines.empty()) return;
  int w = 0;
  for (const std::string& l : lines) w = std::max(w, TextWidth(l, scale));
  const int pad = 2 * scale;
  FillRect(image, x - pad, y - pad, x + w + pad,
           y + static_cast<int>(lines.size()) * LineHeight(scale) + pad, palette::kPanel);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    DrawText(image, x, y + static_cast<int>(i) * LineHeight(scale), lines[i], scale,
             palette::kText);
  }
}

// One bar: a track of `cells` character cells, the value drawn from the center, clipped at the
// ends with an arrow head when it exceeds the full scale.
void DrawBar(Image* image, int x, int y, int track_w, int h, double value, double full_scale,
             int scale) {
  const int mid = x + track_w / 2;
  FillRect(image, x, y, x + track_w, y + h, Rgba{255, 255, 255, 40});
  const double f = std::clamp(value / full_scale, -1.0, 1.0);
  const int len = static_cast<int>(std::lround(f * (track_w / 2)));
  const Rgba c = value >= 0 ? palette::kBarPositive : palette::kBarNegative;
  if (len > 0) FillRect(image, mid, y + scale, mid + len, y + h - scale, c);
  if (len < 0) FillRect(image, mid + len, y + scale, mid, y + h - scale, c);
  if (std::abs(value) > full_scale) {
    // Arrow head just outside the track's end.
    const int dir = value > 0 ? 1 : -1;
    const int tip = dir > 0 ? x + track_w + 2 * scale : x - 2 * scale;
    for (int k = 0; k < h / 2; ++k) {
      const int x0 = tip - dir * (h / 2 - k);
      FillRect(image, std::min(x0, tip), y + k, std::max(x0, tip) + 1, y + k + 1, c);
      FillRect(image, std::min(x0, tip), y + h - 1 - k, std::max(x0, tip) + 1, y + h - k, c);
    }
  }
  FillRect(image, mid, y, mid + std::max(1, scale / 2), y + h, palette::kBarAxis);
}

void DrawForces(Image* image, const ForceReading& f, const OverlayOptions& o, int scale) {
  struct Row {
    const char* label;
    double value;
    double full;
    const char* unit;
  };
  const Row rows[] = {{"X", f.x, o.force_full_scale_n, "N"},
                      {"Y", f.y, o.force_full_scale_n, "N"},
                      {"Z", f.z, o.force_full_scale_n, "N"},
                      {"R", f.r, o.torque_full_scale_nm, "Nm"}};
  const int cw = kCellWidth * scale, lh = LineHeight(scale);
  const int track_w = 10 * cw;
  const int value_chars = 9;
  const int panel_w = 2 * cw + track_w + cw + value_chars * cw;
  const int pad = 2 * scale;
  const int x0 = image->width - panel_w - 3 * pad;
  const int y0 = 2 * pad;
  FillRect(image, x0 - pad, y0 - pad, x0 + panel_w + 2 * pad, y0 + 5 * lh + pad, palette::kPanel);
  DrawText(image, x0, y0, "wrist force", scale, palette::kText);
  for (int i = 0; i < 4; ++i) {
    const Row& r = rows[i];
    const int y = y0 + (i + 1) * lh;
    DrawText(image, x0, y, r.label, scale, palette::kText);
    DrawBar(image, x0 + 2 * cw, y + scale, track_w, lh - 2 * scale, r.value, r.full, scale);
    const std::string v = std::string(r.unit) == "N" ? fmt::format("{:+7.3f} N", r.value)
                                                     : fmt::format("{:+.4f}Nm", r.value);
    DrawText(image, x0 + 2 * cw + track_w + cw, y, v, scale, palette::kText);
  }
}

void DrawMarker(Image* image, const Eigen::Vector2d& p, ContactMarker::Kind kind, int scale) {
  const double r = 3.5 * scale + 1;
  if (kind == ContactMarker::Kind::kPredicted) {
    StrokeRing(image, p.x(), p.y(), r + 1.2, 1.2 * scale + 2.4, palette::kMarkerOutline);
    StrokeRing(image, p.x(), p.y(), r, 1.2 * scale, palette::kPredicted);
  } else {
    FillDisc(image, p.x(), p.y(), r * 0.8 + 1.2, palette::kMarkerOutline);
    FillDisc(image, p.x(), p.y(), r * 0.8, palette::kObserved);
  }
}

}  // namespace

void DrawOverlays(Image* image, const RenderSnapshot& s, const View& view,
                  const OverlayOptions& o) {
  const int scale = TextScale(o, image->height);
  const int pad = 4 * scale;
  const int lh = LineHeight(scale);
  const int cw = kCellWidth * scale;

  bool has_predicted = false, has_observed = false;
  if (o.contacts) {
    for (const ContactMarker& m : s.contacts) {
      const auto p = view.Project(m.p_T, image->width, image->height);
      // Off the picture (or nearly in the eye's plane, where the projection blows up): skipped.
      if (!p || !(p->x() > -50 && p->x() < image->width + 50 && p->y() > -50 &&
                  p->y() < image->height + 50)) {
        continue;
      }
      DrawMarker(image, *p, m.kind, scale);
      (m.kind == ContactMarker::Kind::kPredicted ? has_predicted : has_observed) = true;
    }
  }

  std::vector<std::string> top_left;
  if (o.time) top_left.push_back(fmt::format("t = {:.3f} s", s.time_s));
  if (!o.title.empty()) {
    const int max_chars = std::max(8, (image->width / 2 - pad) / cw);
    for (std::string& l : WrapText(o.title, max_chars, 1)) top_left.push_back(std::move(l));
  }
  DrawTextPanel(image, pad, pad, top_left, scale);

  if (o.forces && s.forces) DrawForces(image, *s.forces, o, scale);

  int bottom = image->height - pad;
  if (o.statement && !s.statement.empty()) {
    const int max_chars = (image->width - 2 * pad) / cw;
    const std::vector<std::string> lines = WrapText(s.statement, max_chars, 2);
    bottom -= static_cast<int>(lines.size()) * lh;
    DrawTextPanel(image, pad, bottom, lines, scale);
    bottom -= 2 * scale;
  }

  if (has_predicted || has_observed) {
    // Legend, bottom right above the statement.
    std::vector<std::pair<ContactMarker::Kind, const char*>> items;
    if (has_predicted) items.emplace_back(ContactMarker::Kind::kPredicted, "predicted");
    if (has_observed) items.emplace_back(ContactMarker::Kind::kObserved, "observed");
    const int w = 2 * cw + TextWidth("predicted", scale);
    const int x = image->width - pad - w;
    int y = bottom - static_cast<int>(items.size()) * lh - 2 * scale;
    FillRect(image, x - 2 * scale, y - 2 * scale, x + w + 2 * scale,
             y + static_cast<int>(items.size()) * lh + 2 * scale, palette::kPanel);
    for (const auto& [kind, label] : items) {
      DrawMarker(image, Eigen::Vector2d(x + cw * 0.8, y + lh / 2.0), kind, scale);
      DrawText(image, x + 2 * cw, y, label, scale, palette::kText);
      y += lh;
    }
  }
}

}  // namespace lama::render
