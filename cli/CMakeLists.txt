# The thin `weave` executable over the libraries; left at build/weave. Its man pages and bash completion are
# generated from its own option tables after every build (build/man/, build/completion/weave).

# --version: project(VERSION) and, in a checkout, `git describe` at configure time (none without git).
set(WEAVE_GIT_DESCRIBE "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --tags --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE WEAVE_GIT_DESCRIBE
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
  if(NOT git_rc EQUAL 0)
    set(WEAVE_GIT_DESCRIBE "")
  endif()
endif()
add_subdirectory(watch)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)

add_executable(weave
  main.cpp
  generate_docs.cpp
  cmd_knit2wcode.cpp
  cmd_check.cpp
  cmd_compile.cpp
  cmd_run.cpp
  cmd_repl.cpp
  cmd_mcu_emulator.cpp
  cmd_export.cpp
  cmd_fmt.cpp
  cmd_predict.cpp
  cmd_watch.cpp
  cmd_lsp.cpp
  unified_diff.cpp
  json_summary.cpp
)
target_include_directories(weave PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(weave PRIVATE weave::lang weave::pipeline weave::predict weave::wcode weave::compiler weave::exports weave::runtime weave::hal weave::mcu_emulator weave::watch weave::lsp CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
set_target_properties(weave PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
weave_warnings(weave)

# The pages and the completion are regenerated whenever the binary changes, so a subcommand or
# option added anywhere in cli/ appears in them once built; nothing lists the commands by hand.
set(WEAVE_MAN_DIR ${PROJECT_BINARY_DIR}/man CACHE INTERNAL "generated man pages")
set(WEAVE_COMPLETION ${PROJECT_BINARY_DIR}/completion/weave CACHE INTERNAL "generated bash completion")
add_custom_command(TARGET weave POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${WEAVE_MAN_DIR}
  COMMAND $<TARGET_FILE:weave> --generate-man ${WEAVE_MAN_DIR}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/completion
  COMMAND $<TARGET_FILE:weave> --generate-completion ${WEAVE_COMPLETION}
  COMMENT "weave: man pages and bash completion from the option tables"
  VERBATIM)

install(TARGETS weave RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${WEAVE_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")
install(FILES ${WEAVE_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
