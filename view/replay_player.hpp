#pragma once
// The player that draws a run on a canvas (view/replay_player.js, embedded at build time): the
// static replay and the studio page both draw with it.
#include <string_view>

namespace sbs::embedded {
/// The text of view/replay_player.js: defines the global `SbsPlayer` (Arena, legend, colours).
extern const std::string_view replay_player_js;
/// The text of view/replay_html.js: the static replay's timeline over SbsPlayer.
extern const std::string_view replay_html_js;
}  // namespace sbs::embedded
