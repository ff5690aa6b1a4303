# Install layout and the Debian package. Included (OPTIONAL) by the top-level CMakeLists.txt.
#   cmake --install BUILD [--prefix P]       binaries, units, udev rules, config, reader library
#   cd BUILD && cpack -G DEB                 proprio_<version>_<arch>.deb
# A package should be configured with -DCMAKE_INSTALL_PREFIX=/usr: the units name /usr/bin/propriod.
include(CMakePackageConfigHelpers)

set(PROPRIO_GEN_DIR ${PROJECT_BINARY_DIR}/install)

# Binaries.
install(TARGETS propriod proprio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Reader library, its C header, pkg-config file and CMake package (proprio::shm).
set_target_properties(proprio_shm PROPERTIES EXPORT_NAME shm)
install(TARGETS proprio_shm EXPORT proprio_shmTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shm_api/include/proprio DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(EXPORT proprio_shmTargets NAMESPACE proprio:: FILE proprio_shmTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/proprio_shm)
file(CONFIGURE OUTPUT ${PROPRIO_GEN_DIR}/proprio_shmConfig.cmake @ONLY CONTENT
"# proprio_shm: reader of the proprio skeleton ring. find_package(proprio_shm) -> proprio::shm
include(\"\${CMAKE_CURRENT_LIST_DIR}/proprio_shmTargets.cmake\")
")
write_basic_package_version_file(${PROPRIO_GEN_DIR}/proprio_shmConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROPRIO_GEN_DIR}/proprio_shmConfig.cmake ${PROPRIO_GEN_DIR}/proprio_shmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/proprio_shm)
file(CONFIGURE OUTPUT ${PROPRIO_GEN_DIR}/proprio-shm.pc @ONLY CONTENT
"prefix=@CMAKE_INSTALL_PREFIX@
libdir=@CMAKE_INSTALL_FULL_LIBDIR@
includedir=@CMAKE_INSTALL_FULL_INCLUDEDIR@

Name: proprio-shm
Description: Reader of the proprio VR skeleton ring in shared memory
Version: @PROJECT_VERSION@
Libs: -L\${libdir} -lproprio_shm
Libs.private: -lm
Cflags: -I\${includedir}
")
install(FILES ${PROPRIO_GEN_DIR}/proprio-shm.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Unit files, with the paths rewritten when installing somewhere other than /usr.
set(PROPRIO_UNIT_SOURCES ${PROJECT_SOURCE_DIR}/systemd/propriod.service
                         ${PROJECT_SOURCE_DIR}/systemd/propriod-user.service)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROPRIO_UNIT_SOURCES})
foreach(unit ${PROPRIO_UNIT_SOURCES})
  get_filename_component(unit_name ${unit} NAME)
  file(READ ${unit} unit_text)
  string(REPLACE "/usr/bin/propriod" "${CMAKE_INSTALL_FULL_BINDIR}/propriod" unit_text "${unit_text}")
  string(REPLACE "/etc/proprio/" "${CMAKE_INSTALL_FULL_SYSCONFDIR}/proprio/" unit_text "${unit_text}")
  file(WRITE ${PROPRIO_GEN_DIR}/${unit_name} "${unit_text}")
endforeach()
install(FILES ${PROPRIO_GEN_DIR}/propriod.service DESTINATION lib/systemd/system)
install(FILES ${PROPRIO_GEN_DIR}/propriod-user.service DESTINATION lib/systemd/user RENAME propriod.service)

# udev rules (written in udev/; installed when present).
if(EXISTS ${PROJECT_SOURCE_DIR}/udev/70-proprio.rules)
  install(FILES ${PROJECT_SOURCE_DIR}/udev/70-proprio.rules DESTINATION lib/udev/rules.d)
else()
  message(STATUS "proprio: udev/70-proprio.rules not found; it will not be installed")
endif()

# The documented default configuration; /etc for a /usr prefix (GNUInstallDirs' rule).
install(FILES ${PROJECT_SOURCE_DIR}/systemd/propriod.toml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/proprio)
if(EXISTS ${PROJECT_SOURCE_DIR}/docs/service.md)
  install(FILES ${PROJECT_SOURCE_DIR}/docs/service.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()

# Debian package.
# Anything else gives a package whose udev rules udev never reads (/usr/local/lib/udev) and whose
# configuration is not in /etc, so cpack refuses it with the fix instead of building it.
if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  message(STATUS "proprio: CMAKE_INSTALL_PREFIX is ${CMAKE_INSTALL_PREFIX}; configure with "
                 "-DCMAKE_INSTALL_PREFIX=/usr before `cpack -G DEB`")
  file(WRITE ${PROPRIO_GEN_DIR}/deb_prefix_guard.cmake
    "message(FATAL_ERROR \"proprio: this build installs into ${CMAKE_INSTALL_PREFIX}; a .deb needs /usr: "
    "cmake -B ${PROJECT_BINARY_DIR} -DCMAKE_INSTALL_PREFIX=/usr, then cpack -G DEB again\")\n")
  set(CPACK_PRE_BUILD_SCRIPTS ${PROPRIO_GEN_DIR}/deb_prefix_guard.cmake)
endif()
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME proprio)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "VR body-tracking daemon: headset and controller IMUs to a full-body skeleton")
set(CPACK_PACKAGE_CONTACT "proprio maintainers <proprio@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# Shared-library dependencies (libhidapi, libusb, libudev, libsystemd, libtomlplusplus, ...) come
# from dpkg-shlibdeps; the maintainer scripts need adduser and udevadm.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser, udev")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
# libproprio_shm.so.1 is a public library: a shlibs file for packages built against it, and the
# ldconfig trigger so the loader cache knows it right after installation (CPack only adds its
# ldconfig calls to maintainer scripts it writes itself, and ours are in systemd/packaging/).
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
file(WRITE ${PROPRIO_GEN_DIR}/triggers "activate-noawait ldconfig\n")
# The configuration is the administrator's once installed: dpkg keeps local edits on upgrade.
file(WRITE ${PROPRIO_GEN_DIR}/conffiles "${CMAKE_INSTALL_FULL_SYSCONFDIR}/proprio/propriod.toml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${PROPRIO_GEN_DIR}/conffiles
  ${PROPRIO_GEN_DIR}/triggers
  ${PROJECT_SOURCE_DIR}/systemd/packaging/postinst
  ${PROJECT_SOURCE_DIR}/systemd/packaging/prerm
  ${PROJECT_SOURCE_DIR}/systemd/packaging/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
include(CPack)
