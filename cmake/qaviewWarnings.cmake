include_guard(GLOBAL)
# Warnings for qaview's own targets (not for consumers).
function(qaview_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wno-deprecated-declarations)
endfunction()
