#!/usr/bin/env bash
# A real editor as the client: headless Neovim with the shipped setup (editors/nvim) opens the
# paper's file with an error injected; vim.diagnostic.get() must hold the checker's error at
# the line, column and code `sbs check` gives. Then the keys the ftplugin sets, pressed in
# Neovim as a person presses them (tests/lsp_neovim_keys.lua): K, gd, gr, ]d, <leader>ca,
# <C-x><C-o>, <leader>rn.
#   lsp_neovim_test.sh SOURCE_DIR BUILD_DIR [--screens]   (--screens: also in tmux, the screen
#   after each key as BUILD_DIR/lsp_neovim/screens/KEY.txt and .png)
set -euo pipefail
src=$1 build=$2
work=$build/lsp_neovim
rm -rf "$work" && mkdir -p "$work"
broken=$work/broken.sbs
sed 's/B-4: if forward-object and forward-light then push-straight/B-4: if forward-object and forward-light then push-straigt/' \
  "$src/rules/yamada-saito.sbs" > "$broken"
! cmp -s "$broken" "$src/rules/yamada-saito.sbs" || { echo "FAIL: the error was not injected"; exit 1; }
# What the checker says: FILE:LINE:COL: error: ... [CODE]
expected=$("$build/sbs" check "$broken" 2>&1 | sed -n 's/^.*broken\.sbs:\([0-9]*\):\([0-9]*\): error: .*\[\([a-z-]*\)\]$/\1:\2 \3/p' | head -n1 || true)
[[ -n $expected ]] || { echo "FAIL: sbs check found no error"; exit 1; }
export SBS_NVIM_OUT=$work/diagnostics.txt
cd "$work"
timeout 180 nvim --headless --clean --cmd "set runtimepath^=$src/editors/nvim" \
  --cmd "let g:sbs_path = '$build/sbs'" -c "luafile $src/tests/lsp_neovim_check.lua" "$broken" \
  </dev/null >"$work/nvim.log" 2>&1 || { echo "FAIL: nvim exited $?"; cat "$work/nvim.log" "$SBS_NVIM_OUT" 2>/dev/null; exit 1; }
cat "$SBS_NVIM_OUT"
grep -qx 'filetype=sbs' "$SBS_NVIM_OUT" || { echo "FAIL: the buffer is not filetype sbs"; exit 1; }
grep -qx "$expected sbs" "$SBS_NVIM_OUT" || { echo "FAIL: expected '$expected sbs' from vim.diagnostic.get()"; exit 1; }
echo "ok: Neovim shows the checker's error $expected"

export SBS_NVIM_OUT=$work/keys.txt
timeout 180 nvim --headless --clean --cmd "set runtimepath^=$src/editors/nvim" \
  --cmd "let g:sbs_path = '$build/sbs'" -c "luafile $src/tests/lsp_neovim_keys.lua" "$broken" \
  </dev/null >"$work/nvim-keys.log" 2>&1 || { echo "FAIL: the keys (what Neovim said, then each key)"; cat "$work/nvim-keys.log" "$SBS_NVIM_OUT" 2>/dev/null; exit 1; }
cat "$SBS_NVIM_OUT"
for key in iskeyword omnifunc gd K gr ']d' '<leader>ca' '<C-x><C-o>' '<leader>rn'; do
  grep -q "^$key ok " "$SBS_NVIM_OUT" || { echo "FAIL: $key"; exit 1; }
done
echo "ok: Neovim's keys reach the language server"

if [[ ${3:-} == --screens ]]; then  # the same keys in a terminal, 100x32, each screen kept
  export SBS_NVIM_SHOTS=$work/screens SBS_NVIM_OUT=$work/keys-tmux.txt
  rm -rf "$SBS_NVIM_SHOTS" && mkdir -p "$SBS_NVIM_SHOTS"
  tmux -L sbs-nvim-test new-session -d -x 100 -y 32 -e SBS_NVIM_SHOTS -e SBS_NVIM_OUT \
    "nvim --clean --cmd 'set runtimepath^=$src/editors/nvim' --cmd \"let g:sbs_path = '$build/sbs'\" -c 'luafile $src/tests/lsp_neovim_keys.lua' '$broken'"
  for _ in $(seq 1 1800); do grep -qx end "$SBS_NVIM_OUT" 2>/dev/null && break; sleep 0.1; done
  tmux -L sbs-nvim-test kill-server 2>/dev/null || true
  for t in "$SBS_NVIM_SHOTS"/*.txt; do  # each screen as a picture, drawn by Chromium
    python3 -c 'import html, sys; print("<body style=\"margin:8px;background:#1e1e1e;color:#ddd\"><pre style=\"font:14px DejaVu Sans Mono,monospace\">" + html.escape(open(sys.argv[1]).read()) + "</pre>")' "$t" > "${t%.txt}.html"
    chromium --headless=new --no-sandbox --disable-gpu --window-size=900,540 --user-data-dir="$work/chromium" \
      --screenshot="${t%.txt}.png" "file://${t%.txt}.html" >/dev/null 2>&1 || echo "no picture of $t (chromium)"
  done
  ls "$SBS_NVIM_SHOTS"
fi
