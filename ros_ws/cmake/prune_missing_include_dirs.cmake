# Injected into every CMake package of this workspace with -DCMAKE_PROJECT_INCLUDE (see
# colcon_defaults.yaml). The ROS 2 PyPI wheels export CMake targets whose
# INTERFACE_INCLUDE_DIRECTORIES name directories of the machine that built them (for
# example /opt/python/cp311-cp311/include/python3.11); CMake's generate step rejects targets
# that name non-existent paths. At the end of the configure step this removes such entries
# from every imported target of the top-level directory, leaving site-packages untouched.

function(rampgame_prune_missing_include_dirs)
  get_property(_targets DIRECTORY "${CMAKE_SOURCE_DIR}" PROPERTY IMPORTED_TARGETS)
  foreach(_target IN LISTS _targets)
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _dirs)
      continue()
    endif()
    set(_kept "")
    foreach(_dir IN LISTS _dirs)
      # keep generator expressions and paths that exist
      if(_dir MATCHES "^\\$<" OR EXISTS "${_dir}")
        list(APPEND _kept "${_dir}")
      endif()
    endforeach()
    if(NOT _kept STREQUAL _dirs)
      set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
    endif()
  endforeach()
endfunction()

if(NOT RAMPGAME_PRUNE_DEFERRED)
  set(RAMPGAME_PRUNE_DEFERRED TRUE)
  cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL rampgame_prune_missing_include_dirs)
endif()
