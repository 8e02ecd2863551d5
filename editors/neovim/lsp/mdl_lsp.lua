-- The mdl-lsp language server, in nvim-lspconfig's format: with this folder
-- on the runtimepath, `vim.lsp.enable('mdl_lsp')` starts it for MDL files.
-- `vim.lsp.config('mdl_lsp', { ... })` overrides any field, for example
-- `cmd = { '/path/to/mdl-lsp' }` or `settings = { mdl = { searchPaths = { ... } } }`.

---@type vim.lsp.Config
return {
  cmd = { 'mdl-lsp' },
  filetypes = { 'mdl' },
  -- A workspace is the repository, or else the folder that holds the file.
  root_markers = { '.git' },
  settings = {
    mdl = {
      -- Folders searched for modules before MDL_SYSTEM_PATH, MDL_USER_PATH
      -- and the workspace folders (docs/server.md, "Settings").
      searchPaths = {},
    },
  },
}
