# A triangular lattice of COLS x ROWS small disks (d = 7.42 mm) at a spacing of 7.40 mm, so
# every neighbour overlaps by 0.02 mm, with random velocities up to 0.1 m/s and spins up
# to 10 rad/s (Park-Miller in integers: exact in awk's doubles). Every number is written as
# an integer with a decimal exponent, which strtod reads exactly rounded on any machine.
BEGIN {
  s = 12345
  print "id,x,y,vx,vy,spin,diameter,mass,fixed"
  for (j = 0; j < rows; ++j)
    for (i = 0; i < cols; ++i) {
      r[0] = r[1] = r[2] = 0
      for (c = 0; c < 3; ++c) { s = (s * 16807) % 2147483647; r[c] = s % 2001 - 1000 }
      printf "%d,%de-5,%de-6,%de-4,%de-4,%de-2,742e-5,275e-6,0\n", j * cols + i,
             (2 * i + j % 2) * 370, j * 6409, r[0], r[1], r[2]
    }
}
