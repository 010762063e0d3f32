# Figure regression (goldens in figures/golden) and the numeric regression.
shakebox_test(figures_tests
  SOURCES claims_test.cpp figures_test.cpp stress_ring_test.cpp
  LIBS shakebox::figures shakebox::render shakebox::analysis)
