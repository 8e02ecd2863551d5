-- MDL modules are `.mdl` files (section 2.2 of the MDL 1.4 specification).
vim.filetype.add({ extension = { mdl = 'mdl' } })
