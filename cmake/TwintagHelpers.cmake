# Warnings for our own targets only; dependencies are included as SYSTEM.
add_library(twintag_warnings INTERFACE)
target_compile_options(twintag_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

# twintag_add_library(NAME SRCS ... PUBLIC_LINK ... PRIVATE_LINK ...)
# One static library per module; public headers in <module>/include.
function(twintag_add_library name)
  cmake_parse_arguments(ARG "" "" "SRCS;PUBLIC_LINK;PRIVATE_LINK" ${ARGN})
  add_library(${name} STATIC ${ARG_SRCS})
  string(REPLACE "twintag_" "" short_name ${name})
  add_library(twintag::${short_name} ALIAS ${name})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LINK} PRIVATE twintag_warnings ${ARG_PRIVATE_LINK})
endfunction()
