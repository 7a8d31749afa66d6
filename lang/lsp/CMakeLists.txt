# weave::lsp: the recipe language server (`weave lsp`) over the front end: JSON-RPC framing, documents,
# the LSP method table. No compiler and no CGAL: a saved recipe is compiled by a child process.
add_library(weave_lsp
  src/transport.cpp
  src/text.cpp
  src/document.cpp
  src/features.cpp
  src/compile_job.cpp
  src/server.cpp
)
add_library(weave::lsp ALIAS weave_lsp)
weave_public_headers(weave_lsp ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_lsp PUBLIC weave::lang nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
weave_warnings(weave_lsp)
