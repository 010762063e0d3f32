# figure regression tests arrive with the figures pipeline
