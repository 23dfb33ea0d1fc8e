#include "trainer/view/hud_text.hpp"

#include <SDL.h>
#include <SDL_ttf.h>

#include <algorithm>
#include <unordered_map>

namespace pav::trainer {
namespace {

const char* kFontPaths[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono-Bold.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
};

struct Text {
  int x = 0, y = 0;
  std::string s;
  HudRgb rgb = kHudWhite;
  bool big = false;
  int align = -1;  // -1 left, 0 centre, +1 right
};

// alpha-blends (r, g, b) over the pixel at (px, py) of a w x h RGB image; nothing outside it.
void blendPixel(std::vector<std::uint8_t>& rgb, int w, int h, int px, int py, int r, int g, int b,
                int alpha) {
  if (px < 0 || py < 0 || px >= w || py >= h) return;
  std::uint8_t* d = rgb.data() + 3 * (static_cast<std::size_t>(py) * w + px);
  d[0] = static_cast<std::uint8_t>((d[0] * (255 - alpha) + r * alpha) / 255);
  d[1] = static_cast<std::uint8_t>((d[1] * (255 - alpha) + g * alpha) / 255);
  d[2] = static_cast<std::uint8_t>((d[2] * (255 - alpha) + b * alpha) / 255);
}

}  // namespace

struct HudText::Impl {
  int width = 0, height = 0;
  std::vector<Text> texts;
  TTF_Font* font = nullptr;
  TTF_Font* font_big = nullptr;
  bool ttf_started = false;
  // Rendered strings (the HUD's strings change a few a frame); cleared when it grows large.
  std::unordered_map<std::string, SDL_Surface*> cache;

  ~Impl() {
    for (auto& [k, v] : cache) SDL_FreeSurface(v);
    if (font) TTF_CloseFont(font);
    if (font_big) TTF_CloseFont(font_big);
    if (ttf_started) TTF_Quit();
  }

  void open() {
    if (TTF_Init() != 0) return;
    ttf_started = true;
    const int small = std::max(10, height / 36), big = std::max(14, height / 22);
    for (const char* p : kFontPaths) {
      font = TTF_OpenFont(p, small);
      if (!font) continue;
      font_big = TTF_OpenFont(p, big);
      break;
    }
  }

  TTF_Font* fontFor(bool big) const { return big && font_big ? font_big : font; }

  SDL_Surface* rendered(const Text& t) {
    TTF_Font* f = fontFor(t.big);
    if (!f || t.s.empty()) return nullptr;
    std::string key = t.s;
    key += t.big ? '\1' : '\0';
    key.append(reinterpret_cast<const char*>(t.rgb.data()), 3);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    SDL_Surface* raw = TTF_RenderUTF8_Blended(f, t.s.c_str(), SDL_Color{t.rgb[0], t.rgb[1], t.rgb[2], 255});
    if (!raw) return nullptr;
    SDL_Surface* s = SDL_ConvertSurfaceFormat(raw, SDL_PIXELFORMAT_RGBA32, 0);
    SDL_FreeSurface(raw);
    if (!s) return nullptr;
    if (cache.size() > 600) {
      for (auto& [k, v] : cache) SDL_FreeSurface(v);
      cache.clear();
    }
    cache.emplace(std::move(key), s);
    return s;
  }

  // One string: its dark outline (offset a pixel down and right) first, then the glyphs.
  void composite(const Text& t, std::vector<std::uint8_t>& rgb) {
    SDL_Surface* s = rendered(t);
    if (!s) return;
    const int x0 = t.x - (t.align == 0 ? s->w / 2 : t.align > 0 ? s->w : 0);
    const int y0 = t.y - s->h / 2;
    for (int pass = 0; pass < 2; ++pass) {
      for (int y = 0; y < s->h; ++y) {
        const auto* row = static_cast<const std::uint8_t*>(s->pixels) + y * s->pitch;
        for (int x = 0; x < s->w; ++x) {
          const int a = row[4 * x + 3];
          if (a == 0) continue;
          if (pass == 0) {
            blendPixel(rgb, width, height, x0 + x + 1, y0 + y + 1, 0, 0, 0, a * 3 / 4);
          } else {
            blendPixel(rgb, width, height, x0 + x, y0 + y, row[4 * x], row[4 * x + 1], row[4 * x + 2], a);
          }
        }
      }
    }
  }
};

HudText::HudText(int width_px, int height_px) : impl_(std::make_unique<Impl>()) {
  impl_->width = width_px;
  impl_->height = height_px;
  impl_->open();
}

HudText::~HudText() = default;

bool HudText::hasFont() const {
  return impl_->font != nullptr;
}

void HudText::add(int x, int y, std::string s, const HudRgb& c, bool big, int align) {
  impl_->texts.push_back({x, y, std::move(s), c, big, align});
}

void HudText::clear() {
  impl_->texts.clear();
}

void HudText::composite(std::vector<std::uint8_t>& rgb) {
  for (const Text& t : impl_->texts) impl_->composite(t, rgb);
}

int HudText::width(const std::string& s, bool big) const {
  TTF_Font* f = impl_->fontFor(big);
  int w = 0, h = 0;
  if (f && TTF_SizeUTF8(f, s.c_str(), &w, &h) == 0) return w;
  return static_cast<int>(s.size()) * (big ? 14 : 9) * impl_->height / 540;
}

int HudText::lineHeight(bool big) const {
  TTF_Font* f = impl_->fontFor(big);
  return f ? TTF_FontLineSkip(f) : (big ? 26 : 16) * impl_->height / 540;
}

std::vector<std::string> HudText::wrap(const std::string& s, double max_px, bool big) const {
  std::vector<std::string> out;
  std::string line, word;
  const auto flush_word = [&] {
    if (word.empty()) return;
    const std::string joined = line.empty() ? word : line + " " + word;
    if (line.empty() || width(joined, big) <= max_px) {
      line = joined;
    } else {
      out.push_back(line);
      line = word;
    }
    word.clear();
  };
  for (char ch : s) {
    if (ch == ' ') {
      flush_word();
    } else {
      word += ch;
    }
  }
  flush_word();
  if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace pav::trainer
