# Warnings and sanitizers, applied to every rheo target through rheo_warnings().
add_library(rheo_warnings INTERFACE)
target_compile_options(rheo_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # GCC 12 reports false -Wrestrict positives inside std::string (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
# CI builds with RHEO_WERROR=ON: a new warning fails the build instead of scrolling past.
if(RHEO_WERROR)
  target_compile_options(rheo_warnings INTERFACE -Werror)
endif()

if(RHEO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# A library per top-level folder: rheo_<name>, aliased rheo::<name>, include root = repository root.
# rheo_library(name INTERFACE) while a folder has no compiled sources yet.
function(rheo_library name)
  add_library(rheo_${name} ${ARGN})
  add_library(rheo::${name} ALIAS rheo_${name})
  if("${ARGV1}" STREQUAL "INTERFACE")
    target_include_directories(rheo_${name} INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  else()
    target_include_directories(rheo_${name} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(rheo_${name} PRIVATE rheo_warnings)
  endif()
endfunction()
