-- Run by lsp_neovim_test.sh inside Neovim (headless, or in tmux for screen captures) that
-- opened a copy of the paper's file with one typo (push-straigt) using the shipped setup
-- (editors/nvim): presses the keys the ftplugin promises, as a person does, and writes one
-- line per key to $SBS_NVIM_OUT: "KEY ok WHAT" or "KEY FAIL WHY". With $SBS_NVIM_SHOTS (a
-- folder) and $TMUX_PANE, the screen after each key goes to SHOTS/KEY.txt (tmux capture-pane).
local out, shots, pane = {}, os.getenv('SBS_NVIM_SHOTS'), os.getenv('TMUX_PANE')
io.open(os.getenv('SBS_NVIM_OUT'), 'w'):close()
-- Each line as it is known: a key that hangs Neovim still leaves the ones before it said.
local function say(key, ok, what)
  table.insert(out, key .. (ok and ' ok ' or ' FAIL ') .. what)
  local f = io.open(os.getenv('SBS_NVIM_OUT'), 'a')
  f:write(out[#out] .. '\n')
  f:close()
end
local function finish(code)
  local f = io.open(os.getenv('SBS_NVIM_OUT'), 'a')
  f:write('end\n')
  f:close()
  vim.cmd(code == 0 and 'qall!' or 'cquit 1')
end

local co
local function sleep(ms)
  vim.defer_fn(function()
    local ok, err = coroutine.resume(co)
    if not ok then say('lua', false, tostring(err)); finish(1) end
  end, ms)
  coroutine.yield()
end
-- Polls `cond` every 50 ms for up to 60 s (a bound for a loaded machine, not a timing).
local function wait(cond)
  for _ = 1, 1200 do
    local v = cond()
    if v then return v end
    sleep(50)
  end
  return cond()
end
-- As typed: the keys go where a person's would (mappings, prompts such as the code-action list).
-- <leader> is a mapping's word, not a key: typed, it is the leader itself.
local function press(keys) vim.api.nvim_input((keys:gsub('<leader>', (vim.g.mapleader or '\\'):gsub('\\', '<Bslash>')))) end
local function shot(name)
  if not (shots and pane) then return end
  vim.cmd('redraw!')
  sleep(300)
  vim.fn.writefile(vim.fn.systemlist({ 'tmux', 'capture-pane', '-p', '-t', pane }), shots .. '/' .. name .. '.txt')
end
local function find_line(pattern)
  for i, l in ipairs(vim.api.nvim_buf_get_lines(0, 0, -1, false)) do
    if l:find(pattern) then return i end
  end
end
local function cursor_on(pattern, word)
  local n = find_line(pattern)
  local col = vim.api.nvim_buf_get_lines(0, n - 1, n, false)[1]:find(word, 1, true)
  vim.api.nvim_win_set_cursor(0, { n, col + 2 })  -- inside the word, past its first dash
  return n
end
local function floats()
  local w = {}
  for _, id in ipairs(vim.api.nvim_list_wins()) do
    if vim.api.nvim_win_get_config(id).relative ~= '' then table.insert(w, id) end
  end
  return w
end

co = coroutine.create(function()
  local buf = vim.api.nvim_get_current_buf()
  local client = wait(function()
    local c = vim.lsp.buf_get_clients(buf)
    for _, x in pairs(c) do
      if x.server_capabilities and x.server_capabilities.hoverProvider then return x end
    end
  end)
  if not client then say('attach', false, 'no sbs lsp client initialized'); return finish(1) end
  wait(function() return #vim.diagnostic.get(buf) > 0 end)

  -- Words with dashes, and the omnifunc.
  cursor_on('B%-4: if forward%-object', 'forward-object')
  say('iskeyword', vim.fn.expand('<cword>') == 'forward-object', '<cword> = ' .. vim.fn.expand('<cword>'))
  say('omnifunc', vim.bo.omnifunc == 'v:lua.vim.lsp.omnifunc', 'omnifunc = ' .. vim.bo.omnifunc)

  -- gd: to the state's definition.
  local def = find_line('^%s*forward%-object%s*=')
  press('gd')
  local moved = wait(function() return vim.api.nvim_win_get_cursor(0)[1] == def end)
  say('gd', moved, 'cursor at line ' .. vim.api.nvim_win_get_cursor(0)[1] .. ', the definition is line ' .. def)
  shot('gd')

  -- K: a bordered hover window that says what the name is.
  cursor_on('B%-4: if forward%-object', 'forward-object')
  press('K')
  local w = wait(function() return floats()[1] end)
  if w then
    local lines = vim.api.nvim_buf_get_lines(vim.api.nvim_win_get_buf(w), 0, -1, false)
    local text = table.concat(lines, ' ')
    local border = vim.api.nvim_win_get_config(w).border
    -- Wrapped between words: 'linebreak' on, and the window tall enough for the rows that
    -- takes (each line's words laid out greedily at the window's width).
    local width, rows = vim.api.nvim_win_get_width(w), 0
    for _, line in ipairs(lines) do
      local col, n = 0, 1
      for word in line:gmatch('%S+') do
        local wd = vim.fn.strdisplaywidth(word)
        if col > 0 and col + 1 + wd > width then n, col = n + 1, wd else col = col + (col > 0 and 1 or 0) + wd end
      end
      rows = rows + n
    end
    local at_words = vim.api.nvim_win_get_option(w, 'wrap') and vim.api.nvim_win_get_option(w, 'linebreak')
    local wide = #text > width  -- the text must need wrapping for this to say anything
    say('K', text:find('forward-object', 1, true) ~= nil and border ~= nil and at_words and wide and
        vim.api.nvim_win_get_height(w) >= rows and width <= 80,
        'hover "' .. text:sub(1, 80) .. '", border ' .. vim.inspect(border and border[1]) ..
        string.format(', %d columns, %d rows for %d at words, linebreak %s', width, vim.api.nvim_win_get_height(w), rows,
                      tostring(vim.api.nvim_win_get_option(w, 'linebreak'))))
    shot('K')
    vim.api.nvim_win_close(w, true)
  else
    say('K', false, 'no hover window (K ran ' .. vim.fn.maparg('K', 'n') .. ')')
  end

  -- gr: every reference in the quickfix list.
  cursor_on('B%-4: if forward%-object', 'forward-object')
  vim.fn.setqflist({})
  press('gr')
  local refs = wait(function() local q = vim.fn.getqflist(); return #q > 1 and q end)
  local count = 0
  for _, l in ipairs(vim.api.nvim_buf_get_lines(buf, 0, -1, false)) do
    if not l:find('^%s*#') then
      for _ in (' ' .. l .. ' '):gmatch('[^%w%-]forward%-object[^%w%-]') do count = count + 1 end
    end
  end
  say('gr', refs and #refs == count, (refs and #refs or 0) .. ' references listed, ' .. count .. ' in the file')
  shot('gr')
  vim.cmd('cclose')
  vim.api.nvim_set_current_win(vim.fn.bufwinid(buf))

  -- ]d: to the typo's diagnostic; <leader>ca: its quick fix, chosen from the list.
  vim.api.nvim_win_set_cursor(0, { 1, 0 })
  local typo = find_line('push%-straigt')
  press(']d')
  wait(function() return vim.api.nvim_win_get_cursor(0)[1] == typo end)
  say(']d', vim.api.nvim_win_get_cursor(0)[1] == typo, 'cursor at line ' .. vim.api.nvim_win_get_cursor(0)[1] .. ', the error is line ' .. typo)
  shot('next-diagnostic')
  for _, f in ipairs(floats()) do vim.api.nvim_win_close(f, true) end
  -- The list of fixes is vim.ui.select's (0.7: inputlist(), which a headless Neovim cannot
  -- be typed into from here): the picker takes the first fix, as "1<CR>" would.
  cursor_on('push%-straigt', 'push-straigt')
  local offered, select = nil, vim.ui.select
  vim.ui.select = function(items, opts, on_choice)
    offered = {}
    for _, it in ipairs(items) do table.insert(offered, ((opts.format_item or tostring)(it))) end
    vim.ui.select = select
    vim.schedule(function() on_choice(items[1], 1) end)
  end
  press('<leader>ca')
  local fixed = wait(function() return offered and find_line('push%-straigt') == nil end)
  vim.ui.select = select
  say('<leader>ca', fixed ~= nil and find_line('B%-4: if forward%-object and forward%-light then push%-straight$') ~= nil,
      'offered ' .. vim.inspect(offered) .. '; line ' .. typo .. ' now: ' .. tostring(vim.api.nvim_buf_get_lines(buf, typo - 1, typo, false)[1]))
  shot('code-action')

  -- <C-x><C-o>: completion of a dashed name from its first letters, where a state goes.
  local blank = find_line('^%s*B%-4:')
  vim.api.nvim_win_set_cursor(0, { blank, 0 })
  press('OB-99: if forward-o<C-x><C-o>')
  local items = wait(function()
    local i = vim.fn.complete_info({ 'items' }).items
    return vim.fn.mode() == 'i' and i and #i > 0 and i
  end)
  local words = {}
  for _, i in ipairs(items or {}) do table.insert(words, i.word) end
  local all = #words > 0
  for _, x in ipairs(words) do all = all and x:find('^forward%-o') ~= nil end
  say('<C-x><C-o>', all, #words .. ' items: ' .. table.concat(words, ', '))
  shot('complete')
  press('<C-e><Esc>u')
  wait(function() return vim.fn.mode() == 'n' and not find_line('B%-99: if forward%-o') end)


  -- <leader>rn: the state renamed at its definition and every use.
  cursor_on('B%-4: if forward%-object', 'forward-object')
  press('<leader>rn')
  sleep(300)
  press('<C-u>forward-thing<CR>')
  local renamed = wait(function() return find_line('^%s*forward%-thing%s*=') and find_line('B%-4: if forward%-thing') end)
  say('<leader>rn', renamed ~= nil, renamed and 'forward-object is now forward-thing' or 'not renamed')
  shot('rename')


  local failed = false
  for _, l in ipairs(out) do failed = failed or l:find(' FAIL ') ~= nil end
  finish(failed and 1 or 0)
end)
local ok, err = coroutine.resume(co)
if not ok then say('lua', false, tostring(err)); finish(1) end
