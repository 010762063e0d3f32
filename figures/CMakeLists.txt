# The figures pipeline (recipes in figures/recipes, goldens in figures/golden).
add_library(shakebox_figures INTERFACE)
add_library(shakebox::figures ALIAS shakebox_figures)
