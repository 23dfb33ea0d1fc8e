# `cmake --install` puts pavtrainer in bin/ and its data in share/pavtrainer/ (found there relative to the
# executable, trainer/session/assets.hpp); `cpack -G DEB` in the build folder packages the same tree for /usr.
install(TARGETS pavtrainer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY assets/scenarios assets/pilots assets/input assets/schema assets/studies DESTINATION ${PAV_INSTALL_DATADIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

set(CPACK_PACKAGE_NAME pavtrainer)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Operator-in-the-loop flight trainer for Personal Aerial Vehicles with dynamic potential field collision avoidance")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # pavtrainer_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "PAV Trainer maintainers")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
find_program(PAV_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(PAV_DPKG_SHLIBDEPS)
  # The runtime libraries the binary links, as Debian names them (OpenCV, PCL, ODE, SDL2, OSMesa, libpng, ...).
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  # What dpkg-shlibdeps gives on Debian 12, for machines without it.
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.35), libgcc-s1 (>= 3.0), libode8 (>= 2:0.16.2), \
libopencv-calib3d406 (>= 4.6.0+dfsg), libopencv-core406 (>= 4.6.0+dfsg), libopencv-imgproc406 (>= 4.6.0+dfsg), \
libosmesa6 (>= 10.2~), libpcl-common1.13 (>= 1.13.0+dfsg), libpcl-filters1.13 (>= 1.13.0+dfsg), \
libpng16-16 (>= 1.6.2-1), libsdl2-2.0-0 (>= 2.0.12), libstdc++6 (>= 11)")
endif()
# Note: as for `make install`, cpack builds the whole project (tests and benchmarks included) first.
include(CPack)
