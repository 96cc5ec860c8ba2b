# One cell of the hexagonal lattice in axial coordinates (Walter-Welch-Amato Sec. IV-A, Fig. 1):
# +x is north-east, +y is north; the six neighbours are (1,0) NE, (0,1) N, (-1,1) NW, (-1,0) SW,
# (0,-1) S, (1,-1) SE.
# Dimensionless lattice indices (one cell = one module), not metres.
int32 x
int32 y
