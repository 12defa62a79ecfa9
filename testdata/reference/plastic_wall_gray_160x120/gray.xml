<?xml version="1.0"?>
<multiplexedilluminaton>
  <name>CODEDILLUMINATION_GRAY_COMPLEMENTS_64x64</name>
  <type>CODEDILLUMINATION_GRAY_COMPLEMENTS</type>
  <horizontallights>64</horizontallights>
  <verticallights>64</verticallights>
  <numpatterns>26</numpatterns>
  <multiplex>gray.multiplex.txt</multiplex>
  <demultiplex>gray.demultiplex.txt</demultiplex>
</multiplexedilluminaton>
