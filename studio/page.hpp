#pragma once
// The studio's page: studio/page/index.html with its style and scripts (the shared player of
// view/replay_player.js first) put in place, all embedded at build time: no file is read and
// nothing is fetched from elsewhere.
#include <string>

namespace sbs::studio {

/// The whole page, one self-contained HTML document.
const std::string& page_html();

}  // namespace sbs::studio
