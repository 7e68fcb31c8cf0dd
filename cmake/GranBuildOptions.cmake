# Interface targets every gran target links: warnings, optional native tuning, sanitizers.
add_library(gran_warnings INTERFACE)
add_library(gran::warnings ALIAS gran_warnings)
target_compile_options(gran_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  $<$<BOOL:${GRAN_WARNINGS_AS_ERRORS}>:-Werror>)

add_library(gran_tuning INTERFACE)
add_library(gran::tuning ALIAS gran_tuning)
if(GRAN_NATIVE)
  target_compile_options(gran_tuning INTERFACE -march=native)
endif()
if(GRAN_SANITIZE)
  target_compile_options(gran_tuning INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(gran_tuning INTERFACE -fsanitize=address,undefined)
endif()
