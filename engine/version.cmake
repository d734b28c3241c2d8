# Writes OUT from IN with the git revision of SOURCE_DIR (`git describe --always --dirty`), "unknown" outside
# a git checkout. configure_file leaves OUT untouched when nothing changed, so only a new revision (or a
# change between clean and dirty) recompiles the one file that holds it.
execute_process(COMMAND git describe --always --dirty --abbrev=10 WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE DOSATOR_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DOSATOR_GIT_REVISION)
  set(DOSATOR_GIT_REVISION unknown)
endif()
configure_file(${IN} ${OUT} @ONLY)
