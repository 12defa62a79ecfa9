<?xml version="1.0"?>
<multiplexedilluminaton>
  <name>PHASESHIFT_4096_1024_256_64x4</name>
  <type>PHASESHIFT</type>
  <periods>4096 1024 256 64</periods>
  <steps>4</steps>
  <gamma>2.2</gamma>
  <numpatterns>32</numpatterns>
</multiplexedilluminaton>
