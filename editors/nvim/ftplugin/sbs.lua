-- .sbs buffers: `sbs lsp` gives diagnostics (check + lint), hover, definition, references,
-- symbols, completion, rename, formatting and quick fixes. The command is g:sbs_path, or
-- `sbs` on PATH. One server serves every .sbs buffer.
--
-- Keys, buffer-local (let g:sbs_no_keys = 1 to set your own):
--   K            hover: what the name under the cursor is (a bordered window, wrapped at words)
--   gd           go to its definition        gr   its references (quickfix list)
--   <leader>rn   rename it everywhere        <leader>ca   quick fixes here
--   [d  ]d       previous / next diagnostic  <C-x><C-o>   complete (insert mode)
vim.bo.commentstring = '# %s'
vim.bo.comments = ':#'
-- Names are words with dashes (forward-object, B-12): `*`, `ciw` and completion take them whole.
vim.opt_local.iskeyword:append('-')
vim.bo.omnifunc = 'v:lua.vim.lsp.omnifunc'

local border = 'rounded'

-- The screen rows `lines` take in a window `width` columns wide that wraps at word ends
-- ('linebreak'); the float is sized by characters, which a line broken at a word can exceed.
local function rows_at_words(lines, width)
  local rows = 0
  for _, line in ipairs(lines) do
    local col, n = 0, 1
    for word in line:gmatch('%S+%s*') do
      local w = vim.fn.strdisplaywidth(word:gsub('%s+$', ''))
      if col > 0 and col + w > width then n, col = n + 1, 0 end
      col = col + vim.fn.strdisplaywidth(word)
      while col > width do n, col = n + 1, col - width end  -- a word longer than the window
    end
    rows = rows + n
  end
  return rows
end

-- The hover window: bordered, at most 80 columns, and wrapped between words, not inside them
-- (`object-threshold` whole on its line). Neovim 0.7's float wraps at the last column.
local function hover(err, result, ctx, conf)
  local buf, win = vim.lsp.handlers.hover(err, result, ctx,
      vim.tbl_extend('force', conf or {}, { border = border, max_width = 80 }))
  if win and vim.api.nvim_win_is_valid(win) then
    vim.api.nvim_win_set_option(win, 'wrap', true)
    vim.api.nvim_win_set_option(win, 'linebreak', true)
    local rows = rows_at_words(vim.api.nvim_buf_get_lines(buf, 0, -1, false), vim.api.nvim_win_get_width(win))
    vim.api.nvim_win_set_height(win, math.max(1, math.min(rows, vim.o.lines - 4)))
  end
  return buf, win
end

local config = {
  name = 'sbs',
  cmd = { vim.g.sbs_path or 'sbs', 'lsp' },
  root_dir = vim.fn.fnamemodify(vim.api.nvim_buf_get_name(0), ':p:h'),
  -- This server's hover only: other servers keep their own look.
  handlers = {
    ['textDocument/hover'] = hover,
  },
}

if vim.lsp.start then
  -- Neovim 0.8 and later: starts the server or attaches the one already running.
  vim.lsp.start(config)
else
  -- Neovim 0.7 (Debian 12): vim.lsp.start_client, one client kept for all buffers.
  local id = vim.g.sbs_lsp_client_id
  if not id or not vim.lsp.get_client_by_id(id) then
    id = vim.lsp.start_client(config)
    vim.g.sbs_lsp_client_id = id
  end
  if id then vim.lsp.buf_attach_client(0, id) end
end

if vim.g.sbs_no_keys ~= 1 then
  local function map(mode, lhs, rhs, desc)
    vim.keymap.set(mode, lhs, rhs, { buffer = 0, silent = true, desc = 'sbs: ' .. desc })
  end
  map('n', 'K', vim.lsp.buf.hover, 'hover')
  map('n', 'gd', vim.lsp.buf.definition, 'go to definition')
  map('n', 'gr', vim.lsp.buf.references, 'references')
  map('n', '<leader>rn', vim.lsp.buf.rename, 'rename')
  map({ 'n', 'x' }, '<leader>ca', vim.lsp.buf.code_action, 'code action')
  map('n', '[d', function() vim.diagnostic.goto_prev({ float = { border = border } }) end, 'previous diagnostic')
  map('n', ']d', function() vim.diagnostic.goto_next({ float = { border = border } }) end, 'next diagnostic')
  -- Undone when the buffer's filetype changes (:set ft=...).
  vim.b.undo_ftplugin = (vim.b.undo_ftplugin and vim.b.undo_ftplugin .. ' | ' or '') ..
      'setlocal iskeyword< omnifunc< commentstring< comments< | silent! nunmap <buffer> K | silent! nunmap <buffer> gd' ..
      ' | silent! nunmap <buffer> gr | silent! nunmap <buffer> <leader>rn | silent! unmap <buffer> <leader>ca' ..
      ' | silent! nunmap <buffer> [d | silent! nunmap <buffer> ]d'
end
