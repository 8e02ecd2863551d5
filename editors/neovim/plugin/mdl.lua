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

-- :MdlPreview opens the preview window of the material at the cursor;
-- :MdlPreview! pins the window to it, so that it does not follow the cursor.
vim.api.nvim_create_user_command('MdlPreview', function(command)
  require('mdl').preview(command.bang)
end, { bang = true, desc = 'Preview the MDL material at the cursor (! pins it)' })

-- The preview window follows the material under the cursor: the cursor's
-- place goes to mdl-lsp once it rests.
vim.api.nvim_create_autocmd('LspAttach', {
  group = vim.api.nvim_create_augroup('mdl_preview_follow', { clear = true }),
  callback = function(args)
    local client = vim.lsp.get_client_by_id(args.data.client_id)
    if client and client.name == 'mdl_lsp' then
      require('mdl').follow_cursor(client, args.buf)
    end
  end,
})
