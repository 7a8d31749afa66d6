" Settings for weave-script buffers: `#` comments and the two-space indents of `weave fmt` (docs/language.md, "Style").
if exists("b:did_ftplugin")
  finish
endif
let b:did_ftplugin = 1

setlocal commentstring=#\ %s comments=:#
setlocal expandtab shiftwidth=2 softtabstop=2 tabstop=8
" `gq` on a whole buffer and `:make` use the formatter and the compiler.
setlocal formatprg=weave\ fmt\ -
setlocal makeprg=weave\ compile\ -q\ %
setlocal errorformat=%f:%l:%c:\ %trror:\ %m,%f:%l:%c:\ %tarning:\ %m,%f:%l:%c:\ %tote:\ %m,%-G%.%#

let b:undo_ftplugin = "setlocal commentstring< comments< expandtab< shiftwidth< softtabstop< tabstop< formatprg< makeprg< errorformat<"
