# Per-target warnings for weave's own code (never for third-party headers).
function(weave_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wpedantic)
endfunction()
