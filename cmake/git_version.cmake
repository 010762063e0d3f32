# Run at every build (target shakebox_git_version): keeps the generated
# shakebox/version.h at the checkout's current git version, so that a
# trajectory never names an older commit than the binary that wrote it.
# configure_file leaves the file alone when nothing changed: no rebuild then.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE SHAKEBOX_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT SHAKEBOX_GIT_VERSION)
  set(SHAKEBOX_GIT_VERSION "unknown")
endif()
configure_file(${SOURCE_DIR}/cmake/version.h.in ${OUTPUT} @ONLY)
