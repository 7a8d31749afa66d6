# Tests of weave::lsp: positions, framing, the server in process, raw sessions through `weave lsp`, and Neovim as a client.
find_program(WEAVE_NVIM_EXE nvim)
if(NOT WEAVE_NVIM_EXE)
  set(WEAVE_NVIM_EXE "")
endif()
weave_test(test_lsp
  SOURCES text_test.cpp transport_test.cpp server_test.cpp session_test.cpp nvim_test.cpp
  LIBS weave::lsp weave::diag)
target_compile_definitions(test_lsp PRIVATE WEAVE_NVIM="${WEAVE_NVIM_EXE}")
