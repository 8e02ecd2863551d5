; MDL injections (nvim-treesitter): comments may hold TODO/FIXME notes.
((comment) @injection.content
  (#set! injection.language "comment"))
