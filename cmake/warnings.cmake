# Warning and sanitizer flags applied to every tubule target through tubule_set_options().
function(tubule_set_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
  if(TUBULE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(TUBULE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Tests that repeat a statistical experiment over many seeds run fewer of them (Debug + ASan is ~20x slower).
  add_compile_definitions(TUBULE_SANITIZED=1)
endif()
