# cmake -DREPEATS=repeats.json -DRUN=run.json -DINDEX=i -P repeat_matches_run.cmake
# Checks that entry INDEX of a liex-actions --fish-synthetic --repeats report (JSON "repeats") holds
# the same Lie and joint accuracies as a separate run with that seed (RUN's top level and
# "by_features").
foreach(v REPEATS RUN INDEX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "repeat_matches_run.cmake: -D${v}= is missing")
  endif()
endforeach()
file(READ ${REPEATS} repeats)
file(READ ${RUN} run)
string(JSON seed GET "${repeats}" repeats seeds ${INDEX})
string(JSON run_seed GET "${run}" seed)
if(NOT seed EQUAL run_seed)
  message(FATAL_ERROR "${REPEATS}: repeat ${INDEX} has seed ${seed}, ${RUN} seed ${run_seed}")
endif()
foreach(kind lie joints)
  string(JSON a GET "${repeats}" repeats ${kind} accuracy ${INDEX})
  string(JSON b GET "${run}" by_features ${kind} accuracy)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "seed ${seed}, ${kind} features: accuracy ${a} in the repeats of ${REPEATS}, ${b} in ${RUN}")
  endif()
  message(STATUS "seed ${seed}, ${kind} features: accuracy ${a} in both")
endforeach()
