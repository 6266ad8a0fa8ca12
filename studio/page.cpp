#include "page.hpp"

#include <string_view>

#include "view/replay_player.hpp"

namespace sbs::embedded {
extern const std::string_view studio_page_html, studio_page_css, studio_page_js;
}

namespace sbs::studio {
namespace {

void replace(std::string& s, std::string_view mark, std::string_view with) {
  auto at = s.find(mark);
  if (at != std::string::npos) s.replace(at, mark.size(), with);
}

}  // namespace

const std::string& page_html() {
  static const std::string page = [] {
    std::string s(embedded::studio_page_html);
    replace(s, "/*STUDIO_CSS*/", embedded::studio_page_css);
    replace(s, "/*SBS_PLAYER*/", embedded::replay_player_js);
    replace(s, "/*STUDIO_JS*/", embedded::studio_page_js);
    return s;
  }();
  return page;
}

}  // namespace sbs::studio
