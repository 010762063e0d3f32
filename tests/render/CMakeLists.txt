# The render suite: geometry checks, bad input, and golden images
# (tests/render/golden; regenerate with SHAKEBOX_UPDATE_GOLDEN=1, see render/README.md).
shakebox_test(render_tests
  SOURCES
    canvas_test.cpp
    cli_test.cpp
    colormap_test.cpp
    field_map_test.cpp
    fixtures.cpp
    golden_test.cpp
    movie_test.cpp
    plot_test.cpp
    png_test.cpp
    shared_library_test.cpp
    snapshot_test.cpp
    support.cpp
    text_test.cpp
    ticks_test.cpp
  LIBS shakebox::render shakebox::traj shakebox::analysis shakebox::version
)
