shakebox_test(pool_tests SOURCES tasks_test.cpp LIBS shakebox::pool)

if(SHAKEBOX_MPI)
  # The pool really started by mpirun, 1 master + 2 workers on the 2 cores
  # (--oversubscribe); root in CI containers needs --allow-run-as-root. An
  # MPI other than Open MPI gets only its -np flag.
  add_executable(pool_mpi_check pool_mpi_check.cpp)
  target_link_libraries(pool_mpi_check PRIVATE shakebox::pool)
  shakebox_warnings(pool_mpi_check)
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE mpiexec_version
                  ERROR_QUIET)
  set(mpirun ${MPIEXEC_EXECUTABLE})
  set(mpirun_dies ${MPIEXEC_EXECUTABLE})
  if(mpiexec_version MATCHES "Open MPI|OpenRTE")
    list(APPEND mpirun --allow-run-as-root --oversubscribe)
    # When a rank dies mpirun sends the others SIGTERM and, by default, SIGKILL
    # one second later: on this loaded 2-core machine rank 0 sometimes gets no
    # core in that second to say which job ran there (docs/mpi.md). Five
    # seconds give it one in the tests where a rank dies; what is checked
    # stays the same.
    set(mpirun_dies ${mpirun} --mca odls_base_sigkill_timeout 5)
  endif()
  set(out ${CMAKE_BINARY_DIR}/test-output/pool)
  foreach(np 1 3)
    add_test(NAME pool.mpi.np${np}
             COMMAND ${mpirun} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:pool_mpi_check> all
                     ${out}/np${np})
  endforeach()
  add_test(NAME pool.mpi.worker_dies
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_worker_dies.sh ${mpirun_dies} ${MPIEXEC_NUMPROC_FLAG} 3
                   -- $<TARGET_FILE:pool_mpi_check> ${out}/dies)
  set_tests_properties(pool.mpi.np1 pool.mpi.np3 pool.mpi.worker_dies
                       PROPERTIES TIMEOUT 120 PROCESSORS 2)
  # shakebox study under mpirun against the serial run of the same small
  # study (the fixture): -np 3, a worker killed mid-run and the second
  # invocation, -np 1 and the refusals (study_mpi.sh says what each checks).
  set(study_tests pool.mpi.study_serial pool.mpi.study_same pool.mpi.study_dies
                  pool.mpi.study_single)
  foreach(mode serial same dies single)
    set(launcher ${mpirun})
    if(mode STREQUAL "dies")
      set(launcher ${mpirun_dies})
    endif()
    add_test(NAME pool.mpi.study_${mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_mpi.sh ${mode} ${launcher}
                     ${MPIEXEC_NUMPROC_FLAG} -- $<TARGET_FILE:shakebox> ${out}/study)
  endforeach()
  set_tests_properties(${study_tests} PROPERTIES TIMEOUT 300 PROCESSORS 2)
  set_tests_properties(pool.mpi.study_serial PROPERTIES FIXTURES_SETUP mpi_study)
  set_tests_properties(pool.mpi.study_same pool.mpi.study_dies pool.mpi.study_single
                       PROPERTIES FIXTURES_REQUIRED mpi_study)
  if(SHAKEBOX_SANITIZE)
    # Open MPI leaves allocations behind in MPI_Finalize, many of them made by
    # components it has dlclose()d by then: LeakSanitizer reports them from
    # "<unknown module>", which no suppression by library name can match. .ci/run
    # leaves pool.mpi.study_* out of its sanitized pass (minutes of engine).
    set_tests_properties(pool.mpi.np1 pool.mpi.np3 pool.mpi.worker_dies ${study_tests} PROPERTIES
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()
