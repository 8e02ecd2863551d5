-- :MdlBuildParser compiles the tree-sitter parser of MDL again (after an
-- update of the grammar); MDL buffers build it on their own when it is missing.
vim.api.nvim_create_user_command('MdlBuildParser', function()
  local built, message = require('mdl').build_parser()
  if built then
    vim.notify('mdl: parser built at ' .. require('mdl').parser_path())
  else
    vim.notify('mdl: ' .. message, vim.log.levels.ERROR)
  end
end, { desc = 'Build the tree-sitter parser of MDL' })
