" Vim syntax file for weave-script recipes (*.weave): docs/language.md, docs/editors.md.
" The keywords are the grammar's (the kw_* rules of lang/include/weave/lang/grammar.hpp);
" tests/lang/editors_test.cpp fails when the two lists differ.
if exists("b:current_syntax")
  finish
endif

" Declarations and the words inside statements.
syn keyword weaveDeclaration import machine material piece builtin
syn keyword weaveKeyword surface source warp inlay after rows dart from to boundary every by

" Names the analyser gives a meaning (not reserved: a material may not be named so, though).
syn keyword weaveConstant true false auto center left right
syn keyword weaveType length angle number direction position positions string unit contained

syn match weaveComment "#.*$" contains=weaveTodo,@Spell
syn keyword weaveTodo TODO FIXME XXX contained
syn region weaveString start=+"+ end=+"+ oneline contains=@Spell

" A number and the unit after it: `2 mm`, `-0.5e3`, `[1, 0, 0] cm` (the unit after `]`).
syn match weaveNumber "\<-\=\d\+\(\.\d\+\)\=\([eE][+-]\=\d\+\)\=" nextgroup=weaveUnit skipwhite
syn match weaveNumber "-\d\+\(\.\d\+\)\=\([eE][+-]\=\d\+\)\=" nextgroup=weaveUnit skipwhite
syn match weaveUnit "\<\(by\|to\|from\|after\|rows\|every\)\@!\h\w*\>" contained
syn match weaveRange "\.\."

" The name a declaration introduces, and a call's name.
syn match weaveDefined "\(\<\(machine\|material\|piece\)\s\+\)\@<=\h\w*"
syn match weaveDefined "\(\<builtin\s\+\(surface\|source\)\s\+\)\@<=\h\w*"
syn match weaveCall "\<\h\w*\ze\s*("
" Parameter types in a `builtin` declaration: `radius: length` (a base is written `name : base`).
syn match weaveParamType "\(\w:\s*\)\@<=\h\w*"

hi def link weaveDeclaration Statement
hi def link weaveKeyword Keyword
hi def link weaveConstant Constant
hi def link weaveType Type
hi def link weaveParamType Type
hi def link weaveComment Comment
hi def link weaveTodo Todo
hi def link weaveString String
hi def link weaveNumber Number
hi def link weaveUnit Special
hi def link weaveRange Operator
hi def link weaveDefined Identifier
hi def link weaveCall Function

let b:current_syntax = "weave"
