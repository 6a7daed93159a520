# cmake -DSCENARIO=EXE -DSET=EXE -DDIR=regressions -P replay_regressions.cmake
# Runs both replays (the second even when the first fails) so every regression is listed.
set(failed "")
foreach(h SCENARIO SET)
  string(TOLOWER ${h} sub)
  execute_process(COMMAND ${${h}} ${DIR}/${sub} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    list(APPEND failed ${sub})
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "fuzz regressions fail in: ${failed}")
endif()
