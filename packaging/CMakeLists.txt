# Installation and the Debian packages (CPack DEB), docs/packaging.md:
#   wildocc          the CLI, wildocc-render, resources, docs, man pages, bash completion
#   wildocc-offocc   OFFOcc's helper (train/infer/ablate/baseline): LibTorch, recommended by wildocc
#   wildocc-studio   the GUI, its desktop entry, icons, AppStream metainfo and MIME type
set(WILDOCC_DOC_DIR ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/ontology ${PROJECT_SOURCE_DIR}/resources/configs
        DESTINATION ${CMAKE_INSTALL_DATADIR}/wildocc COMPONENT wildocc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/wildocc COMPONENT wildocc)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/wildocc COMPONENT wildocc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/packaging/slurm/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wildocc/slurm
        COMPONENT wildocc USE_SOURCE_PERMISSIONS)

# Desktop integration.
install(FILES desktop/wildocc-studio.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications COMPONENT studio)
install(FILES desktop/wildocc-studio.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps COMPONENT studio)
install(FILES desktop/wildocc-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME wildocc-studio.xml
        COMPONENT studio)
configure_file(desktop/io.github.wildocc.Studio.metainfo.xml ${CMAKE_CURRENT_BINARY_DIR}/io.github.wildocc.Studio.metainfo.xml @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/io.github.wildocc.Studio.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo
        COMPONENT studio)
find_program(RSVG_CONVERT rsvg-convert)
if(RSVG_CONVERT)
  foreach(size 16 32 48 64 128 256)
    set(png ${CMAKE_CURRENT_BINARY_DIR}/icons/${size}/wildocc-studio.png)
    add_custom_command(OUTPUT ${png}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/icons/${size}
      COMMAND ${RSVG_CONVERT} -w ${size} -h ${size} -o ${png} ${CMAKE_CURRENT_SOURCE_DIR}/desktop/wildocc-studio.svg
      DEPENDS desktop/wildocc-studio.svg)
    list(APPEND WILDOCC_ICON_PNGS ${png})
    install(FILES ${png} DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps COMPONENT studio)
  endforeach()
  add_custom_target(wildocc_icons ALL DEPENDS ${WILDOCC_ICON_PNGS})
else()
  message(STATUS "rsvg-convert not found (librsvg2-bin): the packages get the SVG icon only")
endif()

# Man pages and bash completion, from the executables' own --help; not in a
# sanitizer or fuzzing build (its executables report leaks at exit, and no
# package is made from it).
if(WILDOCC_SANITIZE OR WILDOCC_BUILD_FUZZERS)
  return()
endif()
find_program(HELP2MAN help2man)
set(WILDOCC_MAN_DIR ${CMAKE_CURRENT_BINARY_DIR}/man)
set(WILDOCC_COMPLETION ${CMAKE_CURRENT_BINARY_DIR}/completion/wildocc)
set(WILDOCC_DOC_TARGETS wildocc)
set(WILDOCC_MAN_ARGS ${WILDOCC_MAN_DIR} $<TARGET_FILE:wildocc>)
if(TARGET wildocc-offocc)
  list(APPEND WILDOCC_DOC_TARGETS wildocc-offocc)
endif()
if(TARGET wildocc-render AND TARGET wildocc-studio)
  list(APPEND WILDOCC_DOC_TARGETS wildocc-render wildocc-studio)
  list(APPEND WILDOCC_MAN_ARGS $<TARGET_FILE:wildocc-render> $<TARGET_FILE:wildocc-studio>)
endif()
add_custom_command(OUTPUT ${WILDOCC_COMPLETION}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/completion
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make-completion.sh $<TARGET_FILE:wildocc> ${WILDOCC_COMPLETION}
  DEPENDS ${WILDOCC_DOC_TARGETS} make-completion.sh)
set(WILDOCC_MAN_STAMP ${WILDOCC_MAN_DIR}/wildocc.1.gz)
if(HELP2MAN)
  add_custom_command(OUTPUT ${WILDOCC_MAN_STAMP}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make-man-pages.sh ${WILDOCC_MAN_ARGS}
    DEPENDS ${WILDOCC_DOC_TARGETS} make-man-pages.sh)
  add_custom_target(wildocc_man_pages ALL DEPENDS ${WILDOCC_MAN_STAMP} ${WILDOCC_COMPLETION})
  install(DIRECTORY ${WILDOCC_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT wildocc
          FILES_MATCHING PATTERN "wildocc.1.gz" PATTERN "wildocc-[a-z]*.1.gz" PATTERN "wildocc-studio.1.gz" EXCLUDE)
  install(FILES ${WILDOCC_MAN_DIR}/wildocc-studio.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT studio OPTIONAL)
else()
  message(STATUS "help2man not found: no man pages")
  add_custom_target(wildocc_man_pages ALL DEPENDS ${WILDOCC_COMPLETION})
endif()
install(FILES ${WILDOCC_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT wildocc)

# Each package's copyright and changelog (Debian policy 12.5, 12.7).
set(WILDOCC_CHANGELOG_GZ ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
add_custom_command(OUTPUT ${WILDOCC_CHANGELOG_GZ}
  COMMAND gzip -9n -c ${CMAKE_CURRENT_SOURCE_DIR}/changelog > ${WILDOCC_CHANGELOG_GZ}
  DEPENDS changelog)
add_custom_target(wildocc_changelog ALL DEPENDS ${WILDOCC_CHANGELOG_GZ})
set(WILDOCC_PACKAGE_PAIRS "wildocc=wildocc" "offocc=wildocc-offocc" "studio=wildocc-studio")
if(TARGET wildocc_python)
  list(APPEND WILDOCC_PACKAGE_PAIRS "python=python3-wildocc")
endif()
foreach(pair ${WILDOCC_PACKAGE_PAIRS})  # component=package
  string(REPLACE "=" ";" pair ${pair})
  list(GET pair 0 component)
  list(GET pair 1 package)
  install(FILES copyright ${WILDOCC_CHANGELOG_GZ} DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${package} COMPONENT ${component})
endforeach()

# CPack: one .deb per component, Depends from dpkg-shlibdeps.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME wildocc)
set(CPACK_PACKAGE_VENDOR "WildOcc Studio")
set(CPACK_PACKAGE_CONTACT "WildOcc Studio developers <wildocc@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "3D semantic occupancy ground truth of off-road scenes")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL wildocc studio)
if(TARGET wildocc-offocc)
  list(APPEND CPACK_COMPONENTS_ALL offocc)
endif()
if(TARGET wildocc_python)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://github.com/wildocc/wildocc-studio")
set(CPACK_DEBIAN_WILDOCC_PACKAGE_NAME wildocc)
set(CPACK_DEBIAN_OFFOCC_PACKAGE_NAME wildocc-offocc)
set(CPACK_DEBIAN_STUDIO_PACKAGE_NAME wildocc-studio)
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-wildocc)
# wildocc: its Poisson plugin (<libdir>/wildocc), which wildocc.generate loads.
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "wildocc (= ${PROJECT_VERSION}), python3 (>= 3.11), python3 (<< 3.12), python3-numpy")
set(CPACK_DEBIAN_PYTHON_PACKAGE_RECOMMENDS "python3-torch")
set(CPACK_DEBIAN_PYTHON_DESCRIPTION "WildOcc from Python: occupancy grids, evaluation, ground truth\n import wildocc: the engine on numpy arrays; wildocc.torch for PyTorch.")
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
# Loaded at run time, not linked: Mesa's drivers (llvmpipe, EGL for wildocc-render), a font.
# (libOSMesa is linked: dpkg-shlibdeps adds libosmesa6.)
set(CPACK_DEBIAN_WILDOCC_PACKAGE_DEPENDS "libgl1-mesa-dri, libegl-mesa0, fonts-dejavu-core")
set(CPACK_DEBIAN_WILDOCC_PACKAGE_RECOMMENDS "wildocc-offocc, wildocc-studio")
set(CPACK_DEBIAN_OFFOCC_PACKAGE_DEPENDS "wildocc (= ${PROJECT_VERSION})")
set(CPACK_DEBIAN_STUDIO_PACKAGE_DEPENDS "wildocc (= ${PROJECT_VERSION}), libgl1-mesa-dri, fonts-dejavu-core")
set(CPACK_DEBIAN_WILDOCC_DESCRIPTION "WildOcc command line: generate, convert and score occupancy ground truth\n The wildocc CLI and wildocc-render (offscreen screenshots).")
set(CPACK_DEBIAN_OFFOCC_DESCRIPTION "WildOcc OFFOcc helper: train and run the occupancy network (LibTorch)")
# wildocc-offocc: the OFFOcc plugin behind Pipeline › Run OFFOcc (core/offocc/offocc_plugin.h).
set(CPACK_DEBIAN_STUDIO_PACKAGE_RECOMMENDS "wildocc-offocc")
set(CPACK_DEBIAN_STUDIO_DESCRIPTION "WildOcc Studio: inspect and correct occupancy ground truth (Qt5, VTK)")
set(CPACK_DEBIAN_WILDOCC_PACKAGE_SECTION science)
set(CPACK_DEBIAN_STUDIO_PACKAGE_SECTION science)
set(CPACK_DEBIAN_OFFOCC_PACKAGE_SECTION science)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/packages)
include(CPack)
