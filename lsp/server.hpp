#pragma once
// `sbs lsp`: the Language Server Protocol 3.17 on two file descriptors (docs/lsp.md). One thread
// reads and answers requests; one analyses changed documents (lint, coalesced: the newest text
// of a document is the one diagnosed); one writes (framing.hpp, bounded).
#include <cstddef>

namespace sbs::lsp {

/// Knobs of the server; the defaults are what `sbs lsp` uses.
struct server_options {
  std::size_t max_frame_bytes = 512u << 20;  ///< a frame over this is refused unread (a 50 MB file fits)
  std::size_t output_queue = 64;             ///< messages waiting for a slow client, at most
  double exit_drain_s = 5;                   ///< at exit, how long to wait for output to leave
};

/// Serves until `exit` or the end of input. Returns the exit code: 0 after `shutdown` then
/// `exit` (or the input ending after `shutdown`), 1 otherwise. Logs go to standard error.
int serve(int in_fd, int out_fd, const server_options& options = {});

}  // namespace sbs::lsp
