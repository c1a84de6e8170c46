# cmake --install build --prefix P: the generator (bin/mechgen), the runtime headers
# (include/mechgen/), the CMake package (lib/cmake/mechgen: mechgen::mechgen, mechgen::runtime,
# mechgen_add_model), a pkg-config file for the runtime headers (share/pkgconfig, relocatable),
# the built-in models' shared libraries (lib/mechgen/kernels) and the Python package that loads
# them (lib/python3/dist-packages/mechgen: PYTHONPATH=P/lib/python3/dist-packages).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MECHGEN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/mechgen)

install(TARGETS mechgen mechgen_runtime EXPORT mechgenTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime/mechgen DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mechgenTargets NAMESPACE mechgen:: DESTINATION ${MECHGEN_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mechgenConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/mechgenConfig.cmake
                              INSTALL_DESTINATION ${MECHGEN_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mechgenConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mechgenConfig.cmake ${PROJECT_BINARY_DIR}/mechgenConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/mechgen_add_model.cmake
        DESTINATION ${MECHGEN_INSTALL_CMAKEDIR})

configure_file(${PROJECT_SOURCE_DIR}/cmake/mechgen-runtime.pc.in ${PROJECT_BINARY_DIR}/mechgen-runtime.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/mechgen-runtime.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)

foreach(model ${MECHGEN_MODELS})
  install(TARGETS mechgen_${model}_shared LIBRARY DESTINATION lib/mechgen/kernels)
endforeach()
# python/mechgen finds them from its own folder (lib/python3/dist-packages/mechgen → lib/mechgen/kernels);
# lib/, not the multiarch libdir, where Debian's python3 looks (/usr/lib/python3/dist-packages)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/mechgen DESTINATION lib/python3/dist-packages
        PATTERN __pycache__ EXCLUDE)
