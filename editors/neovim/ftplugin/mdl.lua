-- Buffer settings for MDL: C++-style comments (section 5.2), and the
-- tree-sitter parser for highlighting and folding when it is installed.
vim.bo.commentstring = '// %s'
vim.bo.comments = 's1:/*,mb:*,ex:*/,://'

if require('mdl').ensure_parser() then
  vim.treesitter.start()
  vim.wo[0][0].foldmethod = 'expr'
  vim.wo[0][0].foldexpr = 'v:lua.vim.treesitter.foldexpr()'
  vim.wo[0][0].foldenable = false
end

-- MDL's blocks and statements are C's (sections 5 and 13), so C indenting
-- fits them.
vim.bo.cindent = true
