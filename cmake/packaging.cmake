# `cmake --install` puts pavtrainer in bin/ and its data in share/pavtrainer/ (found there relative to the
# executable, trainer/assets.hpp); `cpack -G DEB` in the build folder packages the same tree for /usr.
install(TARGETS pavtrainer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY assets/scenarios assets/pilots assets/input assets/schema DESTINATION ${PAV_INSTALL_DATADIR})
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
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "@PAV_FALLBACK_DEPENDS@")
endif()
include(CPack)
