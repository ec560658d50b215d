<?xml version="1.0"?>
<!-- The reference study's grid: shear viscosity of sheared inelastic hard spheres, 7 densities x 6
     coefficients of restitution, N = 4*72*5*5 = 7200 in a 14.4:1:1 Lees-Edwards box, shear rate 1.
     This is the sweep that produces doc/validation.md (scripts/validation_report.py; commands in
     examples/sweeps/README.md). The reference itself averages at least 10 runs of 10^7 collisions per
     point: on a cluster set count="10" and production="1e7" (doc/sweeps.md). -->
<Sweep>
  <Grid density="0.4 0.5 0.6 0.7 0.8 0.9 1.0" alpha="0.4 0.5 0.6 0.7 0.8 0.9" shear_rate="1" cells="72,5,5"/>
  <Runs count="2" first_seed="7" on_collapse="tc"/>
  <Length equilibrate="1e6" production="2e6" snapshot_every="5e5"/>
  <Table reference="../../tests/data/paper_viscosity_subset.csv">
    <Key name="viscosity_stress" reference="eta_stress"/>
    <Key name="viscosity_dissipation" reference="eta_dissipation"/>
    <Key name="temperature"/>
    <Key name="v2_ratio_yx"/>
    <Key name="v2_ratio_zx"/>
    <Key name="compressibility_factor"/>
    <Key name="normal_stress_in_plane"/>
    <Key name="normal_stress_out_of_plane"/>
    <Key name="mean_free_time"/>
    <Key name="collisions_per_second"/>
  </Table>
</Sweep>
