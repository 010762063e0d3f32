# The job pool: tasks with needs and cost estimates handed out longest first
# (tasks.h, also the makespan prediction), over MPI when SHAKEBOX_MPI is on
# (mpi_pool.h), and whether this build and process have MPI (mpi.h).
add_library(shakebox_pool STATIC tasks.cpp mpi.cpp mpi_pool.cpp)
if(SHAKEBOX_MPI)
  target_link_libraries(shakebox_pool PUBLIC MPI::MPI_C)
  # The C API only: mpi.h would pull in the deprecated C++ bindings otherwise.
  target_compile_definitions(shakebox_pool PUBLIC SHAKEBOX_HAVE_MPI=1 OMPI_SKIP_MPICXX=1
                                                  MPICH_SKIP_MPICXX=1)
endif()
add_library(shakebox::pool ALIAS shakebox_pool)
target_include_directories(shakebox_pool PUBLIC ${PROJECT_SOURCE_DIR})
shakebox_warnings(shakebox_pool)
