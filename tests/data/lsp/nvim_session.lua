-- A real LSP client against `weave lsp`: headless Neovim 0.7 opens a recipe with a mistake, takes the
-- located diagnostic, applies the "did you mean" fix, asks hover, completion, definition and formatting.
-- Run as `WEAVE=... RECIPE=... nvim --headless --clean -c 'luafile nvim_session.lua'`; exits 0 when every
-- check passed, else 1 with the failures on stderr. Waits are bounded only to stop a hang (LONG), never
-- to decide a result.
local LONG = 120000
local failures = {}
local function check(ok, what)
  if not ok then table.insert(failures, what) end
end
local function finish()
  for _, f in ipairs(failures) do io.stderr:write('FAIL: ' .. f .. '\n') end
  io.stderr:write(#failures == 0 and 'ALL PASSED\n' or '')
  vim.cmd(#failures == 0 and 'qall!' or 'cquit 1')
end

local ok, err = pcall(function()
  local recipe = os.getenv('RECIPE')
  vim.cmd('edit ' .. vim.fn.fnameescape(recipe))
  local buf = vim.api.nvim_get_current_buf()
  local client_id = vim.lsp.start_client({
    cmd = { os.getenv('WEAVE'), 'lsp', '--no-compile-on-save' },
    root_dir = vim.fn.fnamemodify(recipe, ':h'),
  })
  check(client_id ~= nil, 'the client starts')
  vim.lsp.buf_attach_client(buf, client_id)
  local client = vim.lsp.get_client_by_id(client_id)
  check(vim.wait(LONG, function() return client.initialized end, 10), 'initialize completes')

  -- The located diagnostic.
  local function errors() return vim.diagnostic.get(buf, { severity = vim.diagnostic.severity.ERROR }) end
  check(vim.wait(LONG, function() return #errors() > 0 end, 10), 'a diagnostic arrives')
  local d = errors()[1]
  check(d ~= nil and d.lnum == 12 and d.col == 9, 'the diagnostic is at line 13, column 10 (0-based 12, 9)')
  check(d ~= nil and d.message:find('unknown material `coton`; did you mean `cotton`?', 1, true) ~= nil,
        'the message is the CLI\'s: ' .. (d and d.message or 'none'))

  local function at(line, col)
    return { textDocument = { uri = vim.uri_from_bufnr(buf) }, position = { line = line, character = col } }
  end
  local function ask(method, params)
    local res = client.request_sync(method, params, LONG, buf)
    check(res ~= nil and res.err == nil, method .. ' answers without error')
    return res and res.result
  end

  -- The quick fix, applied as the client applies it.
  local actions = ask('textDocument/codeAction', {
    textDocument = { uri = vim.uri_from_bufnr(buf) },
    range = { start = { line = 12, character = 9 }, ['end'] = { line = 12, character = 9 } },
    context = { diagnostics = vim.lsp.diagnostic.get_line_diagnostics(buf, 12) },
  })
  check(actions ~= nil and #actions == 1 and actions[1].kind == 'quickfix', 'one quick fix is offered')
  if actions and actions[1] then vim.lsp.util.apply_workspace_edit(actions[1].edit, 'utf-16') end
  check(vim.api.nvim_buf_get_lines(buf, 12, 13, false)[1] == '  warp = cotton', 'the fix replaced coton by cotton')
  check(vim.wait(LONG, function() return #errors() == 0 end, 10), 'the error goes once the fix is sent (incremental change)')

  -- Hover: a surface with its parameter range, a material with its values, a quantity in mm.
  local h = ask('textDocument/hover', at(9, 14))
  check(h and h.contents.value:find('builtin surface hemisphere', 1, true), 'hover on hemisphere names it')
  check(h and h.contents.value:find('radius: length', 1, true), 'hover on hemisphere lists radius')
  h = ask('textDocument/hover', at(12, 10))
  check(h and h.contents.value:find('diameter = 0.8 mm', 1, true), 'hover on cotton shows its diameter')
  h = ask('textDocument/hover', at(9, 33))
  check(h and h.contents.value:find('length = 46 mm', 1, true), 'hover on 46 mm gives the millimetres')

  -- Completion: a surface call's parameters.
  local c = ask('textDocument/completion', at(9, 23))
  local labels = {}
  for _, i in ipairs(c or {}) do labels[i.label] = i.detail end
  check(labels['radius'] ~= nil, 'completion in hemisphere( offers radius')

  -- Definition: a parent after `:` goes to the standard library's material.
  local def = ask('textDocument/definition', at(4, 16))
  local loc = def and (def.uri and def or def[1])
  check(loc and loc.uri:find('stdlib/materials.weave', 1, true) ~= nil, 'definition of cotton is in stdlib/materials.weave')
  def = ask('textDocument/definition', at(13, 9))
  loc = def and (def.uri and def or def[1])
  check(loc and loc.range.start.line == 4, 'definition of red is its material line')

  -- Formatting: weave fmt's layout.
  local edits = ask('textDocument/formatting', { textDocument = { uri = vim.uri_from_bufnr(buf) },
                                                 options = { tabSize = 2, insertSpaces = true } })
  if edits then vim.lsp.util.apply_text_edits(edits, buf, 'utf-16') end
  check(vim.api.nvim_buf_get_lines(buf, 13, 14, false)[1] == '  weft = red', 'formatting spaced `weft = red`')

  client.stop()
  vim.wait(LONG, function() return client.is_stopped() end, 10)
end)
if not ok then table.insert(failures, 'error in the script: ' .. tostring(err)) end
finish()
