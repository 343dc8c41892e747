# coalesce_add_scenario_tests(FILES f1.yaml ... | DIRECTORY dir [PHYSICS_ONLY]
#                             [PREFIX name] [COMMAND coalesce] [ARGS extra...]
#                             [WORKING_DIRECTORY dir])
#
# Registers every scenario file as a CTest test named PREFIX.<file name>
# (PREFIX defaults to "scenario"): a file with a top-level `world:` or
# `arena:` key runs in physics (`coalesce run FILE --quiet --out ...`), any
# other through `coalesce allocate FILE`; each test fails when the file's
# `expect:` criteria fail (exit 1) or the file is bad (exit 2). ARGS are
# passed to `coalesce run` (for example --engine mujoco); PHYSICS_ONLY skips
# the allocation-only files. Used by
# this repository for its own scenarios and exported with the package.
function(coalesce_add_scenario_tests)
  cmake_parse_arguments(S "PHYSICS_ONLY" "DIRECTORY;PREFIX;COMMAND;WORKING_DIRECTORY" "FILES;ARGS" ${ARGN})
  if(NOT S_PREFIX)
    set(S_PREFIX scenario)
  endif()
  if(NOT S_COMMAND)
    set(S_COMMAND coalesce::coalesce)
  endif()
  set(files ${S_FILES})
  if(S_DIRECTORY)
    file(GLOB dir_files CONFIGURE_DEPENDS ${S_DIRECTORY}/*.yaml)
    list(APPEND files ${dir_files})
  endif()
  foreach(file ${files})
    get_filename_component(name ${file} NAME_WE)
    get_filename_component(abs ${file} ABSOLUTE)
    file(STRINGS ${abs} world_lines REGEX "^(world|arena):")
    if(world_lines)
      add_test(NAME ${S_PREFIX}.${name}
               COMMAND ${S_COMMAND} run ${abs} --quiet --out ${CMAKE_BINARY_DIR}/${S_PREFIX}-out/${name} ${S_ARGS})
    elseif(NOT S_PHYSICS_ONLY)
      add_test(NAME ${S_PREFIX}.${name} COMMAND ${S_COMMAND} allocate ${abs})
    else()
      continue()
    endif()
    if(S_WORKING_DIRECTORY)
      set_tests_properties(${S_PREFIX}.${name} PROPERTIES WORKING_DIRECTORY ${S_WORKING_DIRECTORY})
    endif()
  endforeach()
endfunction()
