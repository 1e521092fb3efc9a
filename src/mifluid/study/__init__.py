"""Studies over many runs: the minimal-model search plan, speed against error, benchmarks, the
shear-wave viscosity measurement and the LAMMPS reference."""
