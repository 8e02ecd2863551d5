-- Builds and finds the tree-sitter parser of MDL for this runtime folder.
--
-- The parser is compiled from the grammar's generated C sources
-- (tree-sitter-mdl/src in the mdl-lsp repository, next to this folder, or
-- the folder named by `vim.g.mdl_grammar_dir`) into `parser/mdl.so` of this
-- folder, where Neovim looks for parsers on the runtimepath.
local M = {}

local this_folder = vim.fn.fnamemodify(debug.getinfo(1, 'S').source:sub(2), ':p:h:h')

function M.grammar_dir()
  return vim.g.mdl_grammar_dir or vim.fs.joinpath(this_folder, '..', '..', 'tree-sitter-mdl')
end

function M.parser_path()
  return vim.fs.joinpath(this_folder, 'parser', 'mdl.so')
end

local function parser_loads()
  local ok, loaded = pcall(vim.treesitter.language.add, 'mdl')
  return ok and loaded
end

--- Compiles the parser; returns true, or false and a message saying why not.
function M.build_parser()
  local src = vim.fs.joinpath(M.grammar_dir(), 'src')
  if vim.fn.filereadable(vim.fs.joinpath(src, 'parser.c')) == 0 then
    return false, 'no parser.c in ' .. src .. ': set vim.g.mdl_grammar_dir to the tree-sitter-mdl folder'
  end
  local compiler = vim.env.CC or 'cc'
  if vim.fn.executable(compiler) == 0 then
    return false, 'no C compiler (`' .. compiler .. '`) to build the MDL parser with'
  end
  local output = M.parser_path()
  vim.fn.mkdir(vim.fs.dirname(output), 'p')
  -- Written beside the target and renamed, so a failed build never leaves a
  -- broken parser for the next start.
  local partial = output .. '.partial'
  local result = vim
    .system({
      compiler, '-shared', '-fPIC', '-O2', '-I', src,
      vim.fs.joinpath(src, 'parser.c'), vim.fs.joinpath(src, 'scanner.c'),
      '-o', partial,
    }, { text = true })
    :wait()
  if result.code ~= 0 then
    os.remove(partial)
    return false, 'building the MDL parser failed:\n' .. (result.stderr or '')
  end
  local renamed, message = os.rename(partial, output)
  if not renamed then
    return false, message
  end
  return true
end

local warned = false

local function mtime(path)
  local stat = vim.uv.fs_stat(path)
  return stat and stat.mtime.sec
end

--- True when the parser loads, building it first when it is missing or
--- older than the grammar's parser.c (a parser cannot be reloaded once
--- Neovim has loaded it, so this is decided before the first load).
function M.ensure_parser()
  local built_at = mtime(M.parser_path())
  local generated_at = mtime(vim.fs.joinpath(M.grammar_dir(), 'src', 'parser.c'))
  if built_at and generated_at and built_at < generated_at then
    M.build_parser()
  end
  if parser_loads() then
    return true
  end
  local built, message = M.build_parser()
  if built and parser_loads() then
    return true
  end
  if not warned then
    warned = true
    vim.notify('mdl: no tree-sitter parser: ' .. (message or 'the built parser does not load'), vim.log.levels.WARN)
  end
  return false
end

--- How long the cursor rests before its place is sent to the server.
local cursor_rest_ms = 150

--- Sends the cursor's place in `buf` to the server (`mdl/cursorMoved`)
--- once it rests, so that an unpinned preview window follows the material
--- under it (the `mdl.preview.followCursor` setting).
function M.follow_cursor(client, buf)
  local timer = assert(vim.uv.new_timer())
  local group = vim.api.nvim_create_augroup('mdl_follow_cursor_' .. buf, { clear = true })
  vim.api.nvim_create_autocmd({ 'CursorMoved', 'CursorMovedI' }, {
    group = group,
    buffer = buf,
    callback = function()
      timer:stop()
      timer:start(cursor_rest_ms, 0, vim.schedule_wrap(function()
        if client:is_stopped() or vim.api.nvim_get_current_buf() ~= buf then
          return
        end
        client:notify('mdl/cursorMoved', vim.lsp.util.make_position_params(0, client.offset_encoding))
      end))
    end,
  })
  vim.api.nvim_create_autocmd({ 'BufWipeout', 'LspDetach' }, {
    group = group,
    buffer = buf,
    once = true,
    callback = function()
      timer:stop()
      timer:close()
      pcall(vim.api.nvim_del_augroup_by_id, group)
    end,
  })
end

--- Opens the preview of the material at the cursor (the last "Preview
--- material" code lens at or above it), pinned to it when `pin` is true.
function M.preview(pin)
  local buf = vim.api.nvim_get_current_buf()
  local client = vim.lsp.get_clients({ bufnr = buf, name = 'mdl_lsp' })[1]
  if not client then
    vim.notify('mdl: no mdl-lsp attached to this buffer', vim.log.levels.ERROR)
    return
  end
  local line = vim.api.nvim_win_get_cursor(0)[1] - 1
  local found
  for _, lens in ipairs(vim.lsp.codelens.get(buf)) do
    if lens.command and lens.command.command == 'mdl.previewMaterial' and lens.range.start.line <= line
      and (not found or lens.range.start.line > found.range.start.line) then
      found = lens
    end
  end
  if not found then
    vim.notify('mdl: there is no material at the cursor', vim.log.levels.WARN)
    return
  end
  local arguments = vim.deepcopy(found.command.arguments)
  if pin then
    table.insert(arguments, { pin = true })
  end
  client:exec_cmd({ title = found.command.title, command = 'mdl.previewMaterial', arguments = arguments }, { bufnr = buf })
end

return M
