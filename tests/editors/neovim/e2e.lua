-- End-to-end test of Neovim 0.11 with the shipped runtime folder
-- (editors/neovim) and the mdl-lsp binary on PATH, run by
-- tests/editors/neovim.sh in a copy of tests/editors/workspace. Each step
-- drives Neovim's own LSP client and tree-sitter as a user's keys would,
-- and fails the run with a message when Neovim does not show the answer.

local workspace = vim.fn.getcwd()
local expected_dir = vim.env.MDL_EDITOR_EXPECTED
local timeout_ms = 20000
-- The client's log (XDG_STATE_HOME/nvim/lsp.log) holds every message.
vim.lsp.set_log_level('debug')

local function fail(message)
  error(message, 2)
end

local function check(condition, message)
  if not condition then
    error(message, 2)
  end
end

local function wait_for(what, predicate)
  if not vim.wait(timeout_ms, predicate, 20) then
    error('timed out waiting for ' .. what, 2)
  end
end

local function step(name)
  io.stdout:write('ok - ' .. name .. '\n')
end

local function lines(buf)
  return vim.api.nvim_buf_get_lines(buf, 0, -1, false)
end

local function text(buf)
  return table.concat(lines(buf), '\n')
end

-- Puts the cursor on the first occurrence of `needle` (plain text) at or
-- after line `from` (1-based), `offset` bytes into it.
local function cursor_on(needle, offset, from)
  local all = lines(0)
  for row = from or 1, #all do
    local column = all[row]:find(needle, 1, true)
    if column then
      vim.api.nvim_win_set_cursor(0, { row, column - 1 + (offset or 0) })
      return row, column - 1 + (offset or 0)
    end
  end
  fail('no `' .. needle .. '` in ' .. vim.api.nvim_buf_get_name(0))
end

local function client_of(buf)
  return vim.lsp.get_clients({ bufnr = buf, name = 'mdl_lsp' })[1]
end

local function request(buf, method, params)
  local answers = vim.lsp.buf_request_sync(buf, method, params, timeout_ms)
  check(answers, method .. ' got no answer')
  for _, answer in pairs(answers) do
    check(not answer.err, method .. ' failed: ' .. vim.inspect(answer.err))
    return answer.result
  end
  fail(method .. ' got no answer')
end

local function position_params()
  return vim.lsp.util.make_position_params(0, client_of(0).offset_encoding)
end

local function messages(buf)
  local found = {}
  for _, diagnostic in ipairs(vim.diagnostic.get(buf)) do
    table.insert(found, diagnostic.message)
  end
  return found
end

local function has_diagnostic(buf, pattern)
  for _, message in ipairs(messages(buf)) do
    if message:find(pattern) then
      return true
    end
  end
  return false
end

local function floating_windows()
  local found = {}
  for _, window in ipairs(vim.api.nvim_list_wins()) do
    if vim.api.nvim_win_get_config(window).relative ~= '' then
      table.insert(found, window)
    end
  end
  return found
end

local function close_floating_windows()
  for _, window in ipairs(floating_windows()) do
    vim.api.nvim_win_close(window, true)
  end
end

local function captures_at(row, column)
  local names = {}
  for _, capture in ipairs(vim.treesitter.get_captures_at_pos(0, row - 1, column)) do
    names[capture.capture] = true
  end
  return names
end

local function main()
  vim.cmd.edit(vim.fs.joinpath(workspace, 'scene', 'main.mdl'))
  local main_buf = vim.api.nvim_get_current_buf()
  check(vim.bo[main_buf].filetype == 'mdl', 'main.mdl has filetype `' .. vim.bo[main_buf].filetype .. '`, not mdl')
  wait_for('mdl_lsp to attach', function()
    return client_of(main_buf) ~= nil and client_of(main_buf).initialized
  end)
  check(client_of(main_buf).root_dir == workspace, 'the root is ' .. tostring(client_of(main_buf).root_dir))
  step('filetype detected and mdl_lsp attached from the shipped lsp/mdl_lsp.lua')

  -- Highlighting: the project's queries through the parser the runtime
  -- folder built.
  check(vim.treesitter.highlighter.active[main_buf] ~= nil, 'tree-sitter highlighting is not active')
  local row, column = cursor_on('export')
  check(captures_at(row, column).keyword, '`export` is not captured as @keyword: ' .. vim.inspect(captures_at(row, column)))
  row, column = cursor_on('import')
  check(captures_at(row, column)['keyword.import'], '`import` is not @keyword.import')
  row, column = cursor_on('diffuse_reflection_bsdf')
  check(captures_at(row, column)['function.call'], 'a called function is not @function.call')
  row, column = cursor_on('df::', 0, row)
  check(captures_at(row, column).module, 'a module qualifier is not @module')
  row, column = cursor_on('0.8')
  check(captures_at(row, column)['number.float'], 'a float literal is not @number.float')
  row, column = cursor_on('color base')
  check(captures_at(row, column)['type.builtin'], '`color` is not @type.builtin')
  step('tree-sitter highlight captures of the shipped queries')

  -- Diagnostics: the module calls `lerp` without importing ::math.
  wait_for('the unknown-name diagnostic on `lerp`', function()
    return has_diagnostic(main_buf, 'lerp')
  end)
  step('diagnostics appear: ' .. messages(main_buf)[1])

  -- A quick fix imports it; the diagnostic follows the edit away.
  cursor_on('lerp')
  vim.lsp.buf.code_action({
    apply = true,
    filter = function(action)
      return action.title == 'Add `using ::math import lerp;`'
    end,
  })
  wait_for('the quick fix to import ::math', function()
    return text(main_buf):find('using ::math import lerp;', 1, true) ~= nil
  end)
  wait_for('the diagnostic to go after the quick fix', function()
    return #vim.diagnostic.get(main_buf) == 0
  end)
  step('code action applied (' .. vim.trim(lines(main_buf)[5]) .. ') and the diagnostic followed the edit')

  -- Typing a mistake brings a diagnostic back; undoing it clears it.
  row = cursor_on('tint(base)')
  local line = lines(main_buf)[row]
  -- Each typed change is an undo step of its own, as in insert mode.
  vim.bo[main_buf].undolevels = vim.bo[main_buf].undolevels
  vim.api.nvim_buf_set_lines(main_buf, row - 1, row, false, { (line:gsub('tint%(base%)', 'tnt(base)')) })
  wait_for('the diagnostic on the typed `tnt`', function()
    return has_diagnostic(main_buf, 'tnt')
  end)
  vim.cmd('silent undo')
  wait_for('the diagnostic on `tnt` to go after undo', function()
    return #vim.diagnostic.get(main_buf) == 0
  end)
  check(text(main_buf):find('using ::math import lerp;', 1, true), 'undo took back more than the typed change')
  step('diagnostics follow typing and undo')

  -- Hover over `tint` shows its signature and description in a float.
  cursor_on('tint(base)')
  close_floating_windows()
  vim.lsp.buf.hover()
  wait_for('the hover window', function()
    return #floating_windows() > 0
  end)
  local hover = text(vim.api.nvim_win_get_buf(floating_windows()[1]))
  check(hover:find('color tint(color c)', 1, true), 'the hover does not show the signature:\n' .. hover)
  check(hover:find('A warmer shade of a colour', 1, true), 'the hover does not show the description:\n' .. hover)
  close_floating_windows()
  step('hover shows the signature and description')

  -- Completion after `df::`.
  local last = #lines(main_buf)
  vim.api.nvim_buf_set_lines(main_buf, last, last, false, {
    'export material other() = material(surface: material_surface(scattering: df::));',
  })
  row, column = cursor_on('df::))', 4, last + 1)
  local completion = request(main_buf, 'textDocument/completion', position_params())
  local items = completion and (completion.items or completion) or {}
  local labels = {}
  for _, item in ipairs(items) do
    labels[item.label] = true
  end
  check(labels.diffuse_reflection_bsdf and labels.specular_bsdf and labels.weighted_layer,
    'completion after df:: lacks the distribution functions: ' .. vim.inspect(vim.tbl_keys(labels)))
  vim.api.nvim_buf_set_lines(main_buf, last, last + 1, false, {})
  step('completion after df:: lists ' .. #items .. ' items')

  -- Definition of `tint` goes to the other module.
  cursor_on('tint(base)')
  vim.lsp.buf.definition()
  wait_for('definition to open lib.mdl', function()
    return vim.api.nvim_buf_get_name(0):find('scene/lib.mdl', 1, true) ~= nil
  end)
  local definition_row = vim.api.nvim_win_get_cursor(0)[1]
  check(lines(0)[definition_row]:find('export color tint', 1, true),
    'definition landed on line ' .. definition_row .. ': ' .. lines(0)[definition_row])
  local lib_buf = vim.api.nvim_get_current_buf()
  vim.cmd.buffer(main_buf)
  step('definition opens lib.mdl at the declaration of tint')

  -- Rename `tint` across both modules.
  cursor_on('tint(base)')
  vim.lsp.buf.rename('shade')
  wait_for('rename to reach both modules', function()
    return text(main_buf):find('shade(base)', 1, true) ~= nil and text(lib_buf):find('export color shade', 1, true) ~= nil
  end)
  check(not text(main_buf):find('tint(', 1, true), 'main.mdl still names tint:\n' .. text(main_buf))
  check(text(main_buf):find('import shade;', 1, true), 'the using declaration was not renamed:\n' .. text(main_buf))
  wait_for('no diagnostics after the rename', function()
    return #vim.diagnostic.get(main_buf) == 0
  end)
  step('rename across two modules')

  -- Formatting through the server.
  vim.cmd.edit(vim.fs.joinpath(workspace, 'scene', 'messy.mdl'))
  local messy_buf = vim.api.nvim_get_current_buf()
  wait_for('mdl_lsp to attach to messy.mdl', function()
    return client_of(messy_buf) ~= nil
  end)
  vim.lsp.buf.format({ bufnr = messy_buf, timeout_ms = timeout_ms })
  local expected = vim.fn.readfile(vim.fs.joinpath(expected_dir, 'messy.mdl'))
  check(vim.deep_equal(lines(messy_buf), expected),
    'formatting gave:\n' .. text(messy_buf) .. '\nexpected:\n' .. table.concat(expected, '\n'))
  step('formatting')

  -- The "Preview material" code lens opens the preview window (a real
  -- mdl-preview under Xvfb), which reads the saved module.
  vim.cmd('silent wall')
  vim.cmd.buffer(main_buf)
  local main_path = vim.api.nvim_buf_get_name(main_buf)
  local function preview_running()
    return vim.system({ 'pgrep', '-f', 'mdl-preview window --live --mdl ' .. main_path }):wait().code == 0
  end
  cursor_on('export material plastic')
  vim.lsp.codelens.refresh({ bufnr = main_buf })
  wait_for('the Preview material code lens', function()
    return #vim.lsp.codelens.get(main_buf) > 0
  end)
  vim.lsp.codelens.run()
  wait_for('the preview window to start', preview_running)
  -- A preview that cannot compile the material or open its window exits
  -- at once; this one stays.
  vim.wait(3000)
  check(preview_running(), 'the preview window exited: see the LSP log')
  step('the Preview material code lens opens the preview window')

  -- The live link: what the window reports reaches the server's log, which
  -- Neovim writes to its LSP log.
  local function logged(needle)
    local file = io.open(vim.lsp.get_log_path())
    if not file then
      return false
    end
    local all = file:read('*a')
    file:close()
    return all:find(needle, 1, true) ~= nil
  end
  wait_for('the preview to report the material', function()
    return logged('the preview shows `plastic` (a new shader)')
  end)
  -- The window's render, saved on request: the mean colour of its centre,
  -- where the ball stands.
  local shots = 0
  local function centre_colour()
    shots = shots + 1
    local path = vim.fs.joinpath(vim.env.MDL_EDITOR_ARTIFACTS, 'neovim-preview-' .. shots .. '.png')
    client_of(main_buf):exec_cmd({ title = 'screenshot', command = 'mdl.previewScreenshot', arguments = { path, 2 } })
    local found
    wait_for('the screenshot ' .. path, function()
      local file = io.open(vim.lsp.get_log_path())
      local all = file and file:read('*a') or ''
      if file then
        file:close()
      end
      local r, g, b = all:match('saved a screenshot to ' .. vim.pesc(path) .. ' after %d+ samples per pixel; its centre averages %[([%d.e-]+),([%d.e-]+),([%d.e-]+)%]')
      if r then
        found = { tonumber(r), tonumber(g), tonumber(b) }
      end
      return found ~= nil
    end)
    return found, path
  end
  local before, before_path = centre_colour()
  check(before[1] > before[2], 'the red plastic is not red: ' .. vim.inspect(before))
  -- A new default colour, unsaved: the same shader, new parameter values.
  row = cursor_on('color(0.8, 0.2, 0.1)')
  vim.bo[main_buf].undolevels = vim.bo[main_buf].undolevels
  vim.api.nvim_buf_set_lines(main_buf, row - 1, row, false, {
    (lines(main_buf)[row]:gsub('color%(0%.8, 0%.2, 0%.1%)', 'color(0.1, 0.8, 0.2)')),
  })
  wait_for('the preview to take the new default', function()
    return logged('the preview shows `plastic` (new parameter values, the same shader)')
  end)
  local after, after_path = centre_colour()
  check(after[2] > after[1] and after[2] > before[2],
    'the ball did not turn green: ' .. vim.inspect(before) .. ' then ' .. vim.inspect(after))
  step('the preview\'s render follows the unsaved colour (' .. before_path .. ', ' .. after_path .. ')')
  -- A mistake: the window keeps its last image and says why.
  row = cursor_on('lerp(')
  vim.bo[main_buf].undolevels = vim.bo[main_buf].undolevels
  vim.api.nvim_buf_set_lines(main_buf, row - 1, row, false, { (lines(main_buf)[row]:gsub('lerp%(', 'lerpp(')) })
  wait_for('the preview to report the error', function()
    return logged('the preview keeps its last image: `plastic` does not compile')
  end)
  wait_for('the error as a diagnostic', function()
    return #vim.diagnostic.get(main_buf, { severity = vim.diagnostic.severity.ERROR }) > 0
  end)
  local kept, kept_path = centre_colour()
  check(kept[2] > kept[1] and kept[2] > kept[3], 'the last good image was not kept: ' .. vim.inspect(kept))
  vim.cmd('silent undo')
  wait_for('the preview to show the fixed text', function()
    return logged('the preview shows `plastic` (unchanged)')
  end)
  step('the live link: unsaved edits reach the preview, a new default keeps the shader, an error keeps the image ('
    .. kept_path .. ')')

  -- Write-back: with mdl.preview.writeBack on, a parameter set as the
  -- window's panel sets it comes back as a workspace/applyEdit, which
  -- Neovim applies to the buffer as one change (one undo).
  local client = client_of(main_buf)
  client.settings = vim.tbl_deep_extend('force', client.settings or {}, { mdl = { preview = { writeBack = true } } })
  client:notify('workspace/didChangeConfiguration', { settings = client.settings })
  vim.bo[main_buf].undolevels = vim.bo[main_buf].undolevels
  client:exec_cmd({ title = 'set a parameter', command = 'mdl.previewSetParameter', arguments = { 'base', { 0.1, 0.2, 0.9 } } })
  wait_for('the written-back colour in the buffer', function()
    return text(main_buf):find('color(0.1, 0.2, 0.9)', 1, true) ~= nil
  end)
  wait_for('the write-back in the log', function()
    return logged('the preview wrote `base = color(0.1, 0.2, 0.9)` of `plastic`')
  end)
  local blue, blue_path = centre_colour()
  check(blue[3] > blue[1] and blue[3] > blue[2], 'the written-back colour is not rendered: ' .. vim.inspect(blue))
  vim.cmd('silent undo')
  check(text(main_buf):find('color(0.1, 0.8, 0.2)', 1, true) ~= nil,
    'one undo does not take the write-back away:\n' .. text(main_buf))
  step('a value set in the preview is written into the buffer as one undoable change, and rendered (' .. blue_path .. ')')
  -- :MdlPreview! pins the open window to the material at the cursor.
  cursor_on('export material plastic')
  vim.cmd('MdlPreview!')
  wait_for('the pinned preview', function()
    return logged('the preview of `plastic` is open already')
  end)
  step(':MdlPreview! pins the open preview to the material at the cursor')

  -- With a folder that holds the SDK's base.mdl, a module importing ::base
  -- checks clean and its definitions lead into base.mdl.
  local base_root = vim.env.MDL_TEST_BASE_ROOT
  if base_root and base_root ~= '' then
    local uses_base = vim.fs.joinpath(workspace, 'scene', 'uses_base.mdl')
    vim.fn.writefile({
      'mdl 1.4;',
      'import ::base::*;',
      'import ::df::*;',
      'export material noisy() = material(',
      '    surface: material_surface(scattering: df::diffuse_reflection_bsdf(',
      '        tint: base::perlin_noise_texture().tnt)));',
    }, uses_base)
    vim.cmd.edit(uses_base)
    local base_buf = vim.api.nvim_get_current_buf()
    wait_for('mdl_lsp to attach to uses_base.mdl', function()
      return client_of(base_buf) ~= nil and client_of(base_buf).initialized
    end)
    -- The field `tnt` is an error only where base.mdl's texture_return is
    -- known; fixing it leaves the module clean.
    wait_for('the diagnostic on the field `tnt` of base::texture_return', function()
      return has_diagnostic(base_buf, 'tnt')
    end)
    row = cursor_on('.tnt')
    vim.api.nvim_buf_set_lines(base_buf, row - 1, row, false, { (lines(base_buf)[row]:gsub('%.tnt', '.tint')) })
    wait_for('uses_base.mdl to check clean', function()
      return #vim.diagnostic.get(base_buf) == 0
    end)
    cursor_on('perlin_noise_texture')
    vim.lsp.buf.definition()
    wait_for('definition to open base.mdl', function()
      return vim.api.nvim_buf_get_name(0):find('base.mdl', 1, true) ~= nil
    end)
    step('a module importing ::base: no diagnostics, definition into base.mdl')
  else
    io.stdout:write('note - MDL_TEST_BASE_ROOT is not set: the ::base step is left out\n')
  end
end

local ok, message = xpcall(main, debug.traceback)
if ok then
  vim.cmd('qall!')
else
  io.stderr:write('not ok - ' .. message .. '\n')
  vim.cmd('cquit! 1')
end
