# `cmake --install` into a scratch prefix must give a manifest the loader
# accepts and that finds the installed library.
string(RANDOM LENGTH 8 suffix)
set(prefix "/tmp/mosaic-install-${suffix}")
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(manifest ${prefix}/share/vulkan/icd.d/mosaic_icd.x86_64.json)
file(READ ${manifest} text)
if(NOT text MATCHES "${prefix}/")
  message(FATAL_ERROR "the installed manifest does not name the installed library:\n${text}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env VK_ICD_FILENAMES=${manifest} XDG_RUNTIME_DIR=${prefix} vulkaninfo --summary
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(REMOVE_RECURSE ${prefix})
if(NOT rc EQUAL 0 OR NOT out MATCHES "deviceName[ \t]*= Mosaic")
  message(FATAL_ERROR "vulkaninfo on the installed Mosaic failed (${rc}):\n${out}\n${err}")
endif()
