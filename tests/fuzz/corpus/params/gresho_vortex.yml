# The Gresho-Chan vortex with `sph run` (SWIFT's parameter-file layout; docs/parameter-files.md).
# Initial conditions first, in the working directory:
#   sph ic gresho --n 64 --out gresho.hdf5
#   sph run examples/gresho_vortex/params.yml --out output/sph_gresho_vortex
# The settings are those of the gresho_vortex program's defaults, which this run reproduces.

Scheme:                      # ours: what SWIFT fixes when it is compiled
  dimension: 2
  kernel: wendland-c4
  viscosity: cullen-dehnen
  adiabatic_index: 1.6666666666666667

InternalUnitSystem:
  UnitMass_in_cgs: 1
  UnitLength_in_cgs: 1
  UnitVelocity_in_cgs: 1
  UnitCurrent_in_cgs: 1
  UnitTemp_in_cgs: 1

TimeIntegration:
  time_begin: 0
  time_end: 1.0
  dt_min: 1e-10
  dt_max: 1e-1

Snapshots:
  basename: gresho
  time_first: 0
  delta_time: 1.0

Statistics:
  delta_time: 0.01

SPH:
  resolution_eta: 1.8
  CFL_condition: 0.3

InitialConditions:
  file_name: gresho.hdf5
  periodic: 1
