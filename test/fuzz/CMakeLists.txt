# Fuzzing the scenario loader (issue 9). With Clang and -DVSERVO_FUZZ=ON: libFuzzer harnesses
# fuzz-scenario and fuzz-set (scripts/fuzz.sh builds and runs them). Otherwise the same
# sources with a replay main, and ctest replays the seed corpus and the saved regressions.
option(VSERVO_FUZZ "Build the libFuzzer harnesses (needs Clang)" OFF)

set(VSERVO_FUZZ_HARNESSES scenario set)
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})

if(VSERVO_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VSERVO_FUZZ needs Clang (libFuzzer); use scripts/fuzz.sh")
endif()

foreach(h IN LISTS VSERVO_FUZZ_HARNESSES)
  if(VSERVO_FUZZ)
    set(target fuzz-${h})
    add_executable(${target} ${fuzz_dir}/fuzz_${h}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    set(target fuzz-replay-${h})
    add_executable(${target} ${fuzz_dir}/fuzz_${h}.cpp ${fuzz_dir}/replay_main.cpp)
    add_test(NAME fuzz_corpus_${h} COMMAND ${target} ${fuzz_dir}/corpus/${h})
  endif()
  target_link_libraries(${target} PRIVATE vservo::io)
  target_compile_definitions(${target} PRIVATE VSERVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# Inputs that crashed the loader once, both harnesses in one test.
if(NOT VSERVO_FUZZ)
  add_test(NAME fuzz_regressions
           COMMAND ${CMAKE_COMMAND} -DSCENARIO=$<TARGET_FILE:fuzz-replay-scenario>
                   -DSET=$<TARGET_FILE:fuzz-replay-set> -DDIR=${fuzz_dir}/regressions
                   -P ${fuzz_dir}/replay_regressions.cmake)
endif()
