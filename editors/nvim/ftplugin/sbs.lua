-- .sbs buffers: `sbs lsp` gives diagnostics (check + lint), hover, definition, references,
-- symbols, completion, rename, formatting and quick fixes. The command is g:sbs_path, or
-- `sbs` on PATH. One server serves every .sbs buffer.
--
-- Keys, buffer-local (let g:sbs_no_keys = 1 to set your own):
--   K            hover: what the name under the cursor is (a bordered window)
--   gd           go to its definition        gr   its references (quickfix list)
--   <leader>rn   rename it everywhere        <leader>ca   quick fixes here
--   [d  ]d       previous / next diagnostic  <C-x><C-o>   complete (insert mode)
vim.bo.commentstring = '# %s'
vim.bo.comments = ':#'
-- Names are words with dashes (forward-object, B-12): `*`, `ciw` and completion take them whole.
vim.opt_local.iskeyword:append('-')
vim.bo.omnifunc = 'v:lua.vim.lsp.omnifunc'

local border = 'rounded'
local config = {
  name = 'sbs',
  cmd = { vim.g.sbs_path or 'sbs', 'lsp' },
  root_dir = vim.fn.fnamemodify(vim.api.nvim_buf_get_name(0), ':p:h'),
  -- This server's hover only: other servers keep their own look.
  handlers = {
    ['textDocument/hover'] = vim.lsp.with(vim.lsp.handlers.hover, { border = border }),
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
