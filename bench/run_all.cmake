# Runs every benchmark program in turn, printing their figures.
separate_arguments(list UNIX_COMMAND "${BENCHES}")
foreach(b IN LISTS list)
  execute_process(COMMAND ${DIR}/${b} --benchmark_counters_tabular=true COMMAND_ERROR_IS_FATAL ANY)
endforeach()
