<?xml version="1.0"?>
<!-- Your own output in every task of a sweep: g(r) by the example plugin examples/plugins/pair_separation at
     two densities of elastic spheres (N = 256, a few seconds). Build the plugin first, then
       ricochet sweep examples/sweeps/pair_separation.xml --out gr --load-plugin PATH/TO/libpair_separation.so
     Each piece's gr/tasks/*/segment-K.results.xml holds the g(r) table; the table below the mean separation. -->
<Sweep>
  <Grid density="0.5 0.9" alpha="1" cells="4,4,4"/>
  <Runs count="1" first_seed="1"/>
  <Length equilibrate="20000" production="40000" snapshot_every="20000"/>
  <Output type="PairSeparation" bins="40" interval="0.1"/>
  <Table>
    <Key name="mean_separation"/>
    <Key name="compressibility_factor"/>
  </Table>
</Sweep>
