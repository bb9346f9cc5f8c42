# The installed layout and the Debian package (CPack DEB): the programs of the device and of its
# technician, the systemd unit, the udev rules, the sysusers.d and tmpfiles.d entries and the
# default configuration (a conffile). Included last from the top-level CMakeLists, so the targets
# exist. scripts/package.sh builds the package; docs/packaging.md explains the choices.
#
# The package's paths are Debian's: configure with CMAKE_INSTALL_PREFIX=/usr (package.sh does), so
# the programs are /usr/bin, the unit /usr/lib/systemd/system and the configuration /etc/sovd.

include(GNUInstallDirs)
# Folders the installation creates are 0755 whatever the umask (lintian: non-standard-dir-perm).
set(CMAKE_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
                                                GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

set(_sov_pkg_src ${PROJECT_SOURCE_DIR}/systemd)
set(_sov_pkg_gen ${PROJECT_BINARY_DIR}/sovd-package)

# Programs: the daemon, the calibration tool, and what a technician uses to check a belt, the sound
# and a recording. A program that this tree does not build (yet) is left out with a note.
set(SOV_PACKAGE_PROGRAMS sovd sovd-config sov-calib sov-belt-play sov-audio-render sov-view)
set(_sov_pkg_programs)
foreach(program IN LISTS SOV_PACKAGE_PROGRAMS)
  if(TARGET ${program})
    list(APPEND _sov_pkg_programs ${program})
  else()
    message(STATUS "sovd package: no target ${program} in this tree, not packaged")
  endif()
endforeach()
install(TARGETS ${_sov_pkg_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Only what the package installs (scripts/package.sh builds this, not the whole tree).
add_custom_target(sov-package-programs)
add_dependencies(sov-package-programs ${_sov_pkg_programs})

# System integration. systemd and udev read /usr/lib (Debian's merged /usr).
install(FILES ${_sov_pkg_src}/sovd.service DESTINATION lib/systemd/system)
install(FILES ${_sov_pkg_src}/99-sovd.rules DESTINATION lib/udev/rules.d)
install(FILES ${_sov_pkg_src}/sovd.sysusers DESTINATION lib/sysusers.d RENAME sovd.conf)
install(FILES ${_sov_pkg_src}/sovd.tmpfiles DESTINATION lib/tmpfiles.d RENAME sovd.conf)

# The default configuration: the "con" helper's service/config/sovd.toml; until it exists, a file
# of comments only (every key has a built-in default, so that is a valid configuration).
set(_sov_pkg_config ${PROJECT_SOURCE_DIR}/service/config/sovd.toml)
if(NOT EXISTS ${_sov_pkg_config})
  set(_sov_pkg_config ${_sov_pkg_gen}/sovd.toml)
  file(WRITE ${_sov_pkg_config}
       "# sovd configuration. Every key has a built-in default; set only what differs here.\n")
endif()
set(SOV_PACKAGE_CONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/sovd)
install(FILES ${_sov_pkg_config} DESTINATION ${SOV_PACKAGE_CONFDIR})

# Documentation: Debian's copyright and change log, this note, sovd(1), the drop-ins for a CAN
# belt and a GigE camera.
set(CPACK_PACKAGE_NAME sovd)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "sovd maintainers <maintainers@sovd.example.org>" CACHE STRING
    "Maintainer field of the Debian package")
string(TIMESTAMP SOV_PACKAGE_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)  # honours SOURCE_DATE_EPOCH
configure_file(${_sov_pkg_src}/debian/changelog.in ${_sov_pkg_gen}/changelog @ONLY)
execute_process(COMMAND gzip -9nc ${_sov_pkg_gen}/changelog OUTPUT_FILE ${_sov_pkg_gen}/changelog.gz
                COMMAND_ERROR_IS_FATAL ANY)
install(FILES ${_sov_pkg_src}/debian/copyright ${_sov_pkg_gen}/changelog.gz
              ${PROJECT_SOURCE_DIR}/docs/packaging.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
set(SOV_PACKAGE_VERSION ${PROJECT_VERSION})
configure_file(${_sov_pkg_src}/sovd.1 ${_sov_pkg_gen}/sovd.1 @ONLY)
execute_process(COMMAND gzip -9nc ${_sov_pkg_gen}/sovd.1 OUTPUT_FILE ${_sov_pkg_gen}/sovd.1.gz
                COMMAND_ERROR_IS_FATAL ANY)
install(FILES ${_sov_pkg_gen}/sovd.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${_sov_pkg_src}/examples/can-belt.conf ${_sov_pkg_src}/examples/gige-camera.conf
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# The Debian architecture of the binaries: the toolchain's processor when cross-compiling (the
# aarch64 toolchain file makes arm64), else dpkg's own. SOV_DEB_ARCHITECTURE overrides both.
function(sov_deb_architecture out)
  string(TOLOWER "${CMAKE_SYSTEM_PROCESSOR}" processor)
  find_program(SOV_DPKG dpkg)
  if(NOT CMAKE_CROSSCOMPILING AND SOV_DPKG)
    execute_process(COMMAND ${SOV_DPKG} --print-architecture OUTPUT_VARIABLE arch
                    OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  elseif(processor MATCHES "^(aarch64|arm64)$")
    set(arch arm64)
  elseif(processor MATCHES "^(x86_64|amd64)$")
    set(arch amd64)
  elseif(processor MATCHES "^armv7")
    set(arch armhf)
  else()
    message(FATAL_ERROR "sovd package: no Debian architecture for processor '${processor}'; "
                        "set SOV_DEB_ARCHITECTURE")
  endif()
  set(${out} ${arch} PARENT_SCOPE)
endfunction()
sov_deb_architecture(_sov_pkg_arch)
set(SOV_DEB_ARCHITECTURE ${_sov_pkg_arch} CACHE STRING "Debian architecture of the package")

# Maintainer scripts and the conffile list; the scripts are 0755, the lists 0644 (lintian).
file(WRITE ${_sov_pkg_gen}/conffiles "${SOV_PACKAGE_CONFDIR}/sovd.toml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${_sov_pkg_src}/debian/postinst ${_sov_pkg_src}/debian/prerm ${_sov_pkg_src}/debian/postrm
    ${_sov_pkg_gen}/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${SOV_DEB_ARCHITECTURE})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Sound of Vision wearable: stereo vision to spatial audio and a haptic belt")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "sovd runs the Sound of Vision sensory-substitution device for blind people: a\n"
    "head-worn stereo camera and IMU give the ground, obstacles, holes, walls,\n"
    "head-height objects and the free direction, rendered as spatial audio and as\n"
    "patterns on a haptic belt.\n"
    "\n"
    "The package holds the daemon (a systemd service), the tools a technician uses,\n"
    "the udev rules that name the devices and the default configuration.")
string(JOIN "" CPACK_DEBIAN_PACKAGE_DESCRIPTION ${CPACK_DEBIAN_PACKAGE_DESCRIPTION})
# By name: the data the daemon loads at run time (libmysofa1's HRTF, the espeak-ng voices) and
# systemd (the unit; sysusers and tmpfiles in the postinst). The libraries: dpkg-shlibdeps on a
# native build. A cross build's arm64 root is an extracted tree without a dpkg database, which
# dpkg-shlibdeps needs, so there the libraries are named: SOV_DEB_CROSS_LIBRARY_DEPENDS, Debian 12's
# packages of what the programs link, with the versions the native package's dpkg-shlibdeps gives
# (`dpkg-deb -f build/release/sovd_*_amd64.deb Depends`; keep the two equal).
# scripts/package-check.sh fails either package when a linked library's package is not a dependency.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd (>= 247), libmysofa1, espeak-ng-data")
set(SOV_DEB_CROSS_LIBRARY_DEPENDS
    "libaravis-0.8-0 (>= 0.8.26), libasound2 (>= 1.0.16), libc6 (>= 2.35), libespeak-ng1 (>= 1.51+dfsg), libgcc-s1 (>= 3.0), libglib2.0-0 (>= 2.28.0), libgpiod2 (>= 1.5.1), libmysofa1 (>= 0.6~), libopencv-calib3d406 (>= 4.6.0+dfsg), libopencv-core406 (>= 4.6.0+dfsg), libopencv-features2d406 (>= 4.6.0+dfsg), libopencv-imgcodecs406 (>= 4.6.0+dfsg), libopencv-imgproc406 (>= 4.6.0+dfsg), libopencv-video406 (>= 4.6.0+dfsg), libstdc++6 (>= 11), libsystemd0, libusb-1.0-0 (>= 2:1.0.16)")
if(CMAKE_CROSSCOMPILING)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", ${SOV_DEB_CROSS_LIBRARY_DEPENDS}")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS udev)
set(CPACK_STRIP_FILES ON)
include(CPack)
