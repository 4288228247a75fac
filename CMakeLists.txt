cmake_minimum_required(VERSION 3.25)
project(mosaic VERSION 0.1.0 LANGUAGES C CXX)

# Mosaic: a Vulkan 1.3 driver that runs on the CPU. See ../shared/DESIGN.md and README.md.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(MOSAIC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOSAIC_WERROR "Treat warnings as errors" OFF)
option(MOSAIC_TESTS "Build the test suite" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths below the checkout's parent and the build directory (which -g puts
  # in the objects) do not enter the cache key, so clones and worktrees side
  # by side share one cache.
  get_filename_component(MOSAIC_CCACHE_BASE ${PROJECT_SOURCE_DIR}/.. ABSOLUTE)
  set(MOSAIC_CCACHE ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${MOSAIC_CCACHE_BASE} CCACHE_NOHASHDIR=1 ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${MOSAIC_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MOSAIC_CCACHE})
endif()

# Vulkan structures are initialised as {sType} by idiom, so missing initialisers are not warned about.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -fno-strict-aliasing)
# Floating point is never contracted, so every target gives the same bits (DESIGN §2).
add_compile_options(-ffp-contract=off)
if(MOSAIC_WERROR)
  add_compile_options(-Werror)
endif()
if(MOSAIC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)
set(MOSAIC_VK_XML /usr/share/vulkan/registry/vk.xml CACHE FILEPATH "Vulkan registry")
set(MOSAIC_SPIRV_GRAMMAR /usr/include/spirv/unified1/spirv.core.grammar.json CACHE FILEPATH "SPIR-V grammar")

# mosaic_glsl_shaders(TARGET name OUTPUT_DIR dir SOURCES files...): compiles GLSL
# to SPIR-V at build time (glslangValidator, Vulkan 1.3), one <file>.spv each, named
# <stem>.spv for .comp files and <file>.spv (stage kept) for the others.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
function(mosaic_glsl_shaders)
  cmake_parse_arguments(S "" "TARGET;OUTPUT_DIR" "SOURCES" ${ARGN})
  set(outputs)
  foreach(src ${S_SOURCES})
    get_filename_component(ext ${src} LAST_EXT)
    if(ext STREQUAL ".comp")
      get_filename_component(name ${src} NAME_WE)
    else()
      get_filename_component(name ${src} NAME)
    endif()
    set(out ${S_OUTPUT_DIR}/${name}.spv)
    add_custom_command(OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${S_OUTPUT_DIR}
      COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -o ${out} ${src}
      DEPENDS ${src} VERBATIM)
    list(APPEND outputs ${out})
  endforeach()
  add_custom_target(${S_TARGET} ALL DEPENDS ${outputs})
endfunction()

add_subdirectory(compiler)
add_subdirectory(raster)
add_subdirectory(icd)
add_subdirectory(tools)
if(MOSAIC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
