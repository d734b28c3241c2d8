# ctest isa_units_link_privately (engine/CMakeLists.txt): every unit compiled for one instruction set
# (engine/src/core/pair_{sse2,avx2,avx512}.cpp) must define exactly one external symbol, its
# pair_evaluators_<isa>() entry point, and no weak or unique ones. Anything else it defines externally
# (an inline function or template instantiated over a type without internal linkage) could be chosen by
# the linker for the baseline code, which would then run instructions the CPU may not have
# (engine/include/dosator/contact/lanes.hpp).
# Arguments: -DNM=<nm> -DOBJECTS=<objects of dosator_core, ;-separated>
set(units "")
foreach(object IN LISTS OBJECTS)
  if(object MATCHES "pair_(sse2|avx2|avx512)\\.cpp\\.o(bj)?$")
    set(isa ${CMAKE_MATCH_1})
    list(APPEND units ${isa})
    execute_process(COMMAND ${NM} -g --defined-only ${object} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${NM} failed on ${object}")
    endif()
    string(STRIP "${symbols}" symbols)
    string(REPLACE "\n" ";" symbols "${symbols}")
    # DW.ref.__gxx_personality_v0: a weak pointer to the C++ runtime's exception personality routine that GCC
    # emits beside unwind tables (the sanitizer build has it): data naming a libstdc++ function, the same in
    # every unit, never code of this unit's instruction set.
    list(FILTER symbols EXCLUDE REGEX " DW\\.ref\\.__gxx_personality_v0$")
    list(LENGTH symbols count)
    if(NOT count EQUAL 1)
      message(FATAL_ERROR "${object}: ${count} external symbols, expected one:\n${symbols}")
    endif()
    # nm: "<address> T <name>"; W/V = weak, u = unique global.
    if(NOT symbols MATCHES "^[0-9a-fA-F]+ T _Z.*pair_evaluators_${isa}")
      message(FATAL_ERROR "${object}: the one external symbol is not a strong pair_evaluators_${isa}: ${symbols}")
    endif()
  endif()
endforeach()
if(units STREQUAL "")
  message(FATAL_ERROR "no per-instruction-set objects among: ${OBJECTS}")
endif()
message(STATUS "one strong external symbol each: ${units}")
