-- A user's whole configuration for MDL, as the README gives it: the
-- shipped runtime folder on the runtimepath, and the language server
-- enabled. The end-to-end test runs Neovim with this file alone.
local repository = vim.fn.fnamemodify(debug.getinfo(1, 'S').source:sub(2), ':p:h:h:h:h')
vim.opt.runtimepath:append(repository .. '/editors/neovim')
vim.lsp.enable('mdl_lsp')
