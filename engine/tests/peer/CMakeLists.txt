# Peer tests (ctest label `peer`, issue 19): dosator's LIGGGHTS decks run by LIGGGHTS itself. They need the
# Debian packages liggghts and openmpi-bin (ci/install-deps.sh installs them in CI) and fail, not skip, when
# LIGGGHTS is missing. Each script is run as `bash SCRIPT DOSATOR_PROGRAM SCRATCH_DIR`; minutes at most.
file(GLOB PEER_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.sh)
foreach(script ${PEER_TEST_SCRIPTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME peer.${name}
           COMMAND bash ${script} $<TARGET_FILE:dosator> ${CMAKE_CURRENT_BINARY_DIR}/scratch/${name})
  set_tests_properties(peer.${name} PROPERTIES LABELS peer TIMEOUT 300)
endforeach()
