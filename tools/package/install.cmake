# The installable package: `cmake --install BUILD --prefix P` puts the
# libraries, their headers, the `coalesce` command and a CMake package
# (find_package(coalesce)) under P. Targets: coalesce::allocation,
# coalesce::sim, coalesce::behaviors, coalesce::run (the run library,
# behaviors/live), coalesce::cli (the command line as a library, cli::Main)
# and the executable coalesce::coalesce. Headers keep the repository's paths under
# include/coalesce (#include "behaviors/live/run.h").
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(COALESCE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/coalesce)
set_target_properties(coalesce_allocation PROPERTIES EXPORT_NAME allocation)
set_target_properties(coalesce_sim PROPERTIES EXPORT_NAME sim)
set_target_properties(coalesce_behaviors PROPERTIES EXPORT_NAME behaviors)
set_target_properties(coalesce_live PROPERTIES EXPORT_NAME run)
set_target_properties(coalesce_cli PROPERTIES EXPORT_NAME cli)
set_target_properties(coalesce_options PROPERTIES EXPORT_NAME options)
install(TARGETS coalesce_options coalesce_allocation coalesce_sim coalesce_behaviors coalesce_live coalesce_cli coalesce
        EXPORT coalesceTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir allocation sim behaviors tools/cli)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/coalesce/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT coalesceTargets NAMESPACE coalesce:: DESTINATION ${COALESCE_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/coalesceConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/coalesceConfig.cmake
                              INSTALL_DESTINATION ${COALESCE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/coalesceConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/coalesceConfig.cmake ${PROJECT_BINARY_DIR}/coalesceConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/CoalesceScenarioTests.cmake
        DESTINATION ${COALESCE_CMAKE_DIR})
