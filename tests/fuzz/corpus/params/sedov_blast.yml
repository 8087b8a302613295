# The 3-D Sedov blast as a SWIFT user runs it: SWIFT's keys and values (some of them SWIFT's
# only, which `sph run` ignores with a warning), plus the one section SWIFT fixes when it is
# compiled (Scheme). In the working directory:
#   python3 examples/sedov_blast/makeIC.py sedov.hdf5 32
#   sph run examples/sedov_blast/params.yml --out output/sph_sedov
MetaData:
  run_name: Sedov
InternalUnitSystem:
  UnitMass_in_cgs:     1
  UnitLength_in_cgs:   1
  UnitVelocity_in_cgs: 1
  UnitCurrent_in_cgs:  1
  UnitTemp_in_cgs:     1
TimeIntegration:
  time_begin: 0.
  time_end:   0.05
  dt_min:     1e-9
  dt_max:     1e-2
Snapshots:
  basename:            sedov
  time_first:          0.
  delta_time:          5e-2
  compression:         1
Statistics:
  delta_time:          1e-3
SPH:
  resolution_eta:        1.2348
  CFL_condition:         0.1
  h_max:                 10.
  minimal_temperature:   0
InitialConditions:
  file_name:  ./sedov.hdf5
  periodic:   1
  smoothing_length_scaling: 3.33
Scheme:
  kernel: cubic
  adiabatic_index: 1.6666666666666667
