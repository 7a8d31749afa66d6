" Filetype detection for weave-script recipes (*.weave): docs/editors.md.
autocmd BufRead,BufNewFile *.weave setfiletype weave
