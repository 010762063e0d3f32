# Figure regression (goldens in figures/golden) and the numeric regression.
shakebox_test(figures_tests
  SOURCES figures_test.cpp
  LIBS shakebox::figures shakebox::render shakebox::analysis)
