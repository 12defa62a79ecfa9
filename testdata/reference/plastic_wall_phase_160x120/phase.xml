<?xml version="1.0"?>
<multiplexedilluminaton>
  <name>PHASESHIFT_4096_256_32x4</name>
  <type>PHASESHIFT</type>
  <periods>4096 256 32</periods>
  <steps>4</steps>
  <gamma>2.2</gamma>
  <numpatterns>24</numpatterns>
</multiplexedilluminaton>
