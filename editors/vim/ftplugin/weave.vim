" Settings for weave-script buffers: `#` comments, the two-space indents of `weave fmt`, :WeaveFormat and :make.
if exists("b:did_ftplugin")
  finish
endif
let b:did_ftplugin = 1

setlocal commentstring=#\ %s comments=:#
setlocal expandtab shiftwidth=2 softtabstop=2 tabstop=8
" `:make` compiles into ./out and lists the diagnostics in the quickfix window.
setlocal makeprg=weave\ compile\ -q\ %\ -o\ out
setlocal errorformat=%f:%l:%c:\ %trror:\ %m,%f:%l:%c:\ %tarning:\ %m,%f:%l:%c:\ %tote:\ %m,%-G%.%#

" :WeaveFormat lays the whole buffer out with `weave fmt -`. A recipe with a syntax error is
" left as it is and the error is shown (the buffer is never replaced by the messages).
if !exists("*s:WeaveFormat")
  function s:WeaveFormat() abort
    let l:errors = tempname()
    let l:out = systemlist("weave fmt - 2>" . shellescape(l:errors), getline(1, "$"))
    if v:shell_error != 0
      echohl ErrorMsg
      for l:line in readfile(l:errors)
        echomsg substitute(l:line, "^<stdin>", expand("%"), "")
      endfor
      echohl None
    elseif l:out != getline(1, "$")
      let l:view = winsaveview()
      call setline(1, l:out)
      if line("$") > len(l:out)
        silent execute (len(l:out) + 1) . ",$delete _"
      endif
      call winrestview(l:view)
    endif
    call delete(l:errors)
  endfunction
endif
command! -buffer -bar WeaveFormat call s:WeaveFormat()

let b:undo_ftplugin = "setlocal commentstring< comments< expandtab< shiftwidth< softtabstop< tabstop< makeprg< errorformat<"
      \ . " | delcommand WeaveFormat"
