# FEM tests (being written)
