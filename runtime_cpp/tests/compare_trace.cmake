# Runs xabsl-run and compares its trace (without the '#' header) to a reference file.
execute_process(COMMAND ${RUN} --ic ${IC} --agent ${AGENT} --ticks 500 --seed ${SEED} --hold ${HOLD}
  OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "xabsl-run exited with ${rc}")
endif()
file(STRINGS ${OUT} got)
file(STRINGS ${EXPECTED} want)
list(FILTER got EXCLUDE REGEX "^#")
if(NOT got STREQUAL want)
  message(FATAL_ERROR "trace differs from ${EXPECTED} (output in ${OUT})")
endif()
