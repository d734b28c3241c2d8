# Tests of the plot scripts that compute numbers (label scripts: they need the program, which the sanitizer
# build of ci/test.sh does not make; the release run of ci/test.sh has the label): each is a bash script run as
# `bash SCRIPT DOSATOR_PROGRAM SCRATCH_DIR SCRIPT_DIR` that makes its inputs with the program, checks the
# command's behaviour and runs the script's own unittest (python3 with numpy, as the plots need).
file(GLOB SCRIPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.sh)
foreach(script ${SCRIPT_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME scripts.${name}
           COMMAND bash ${script} $<TARGET_FILE:dosator> ${CMAKE_CURRENT_BINARY_DIR}/scratch/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(scripts.${name} PROPERTIES LABELS scripts TIMEOUT 300)
endforeach()
